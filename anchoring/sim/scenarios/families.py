"""Every matching scenario family, by name, with what its ground truth can promise.

The base families are in :mod:`~anchoring.sim.scenarios.library`, the harder ones in
:mod:`~anchoring.sim.scenarios.hard`. In an :data:`AMBIGUOUS` family the ground truth says
one thing and nothing a sensor measures can tell it from the other (a look-alike put where
an object stood is a new object, but looks like the old one): its numbers are reported, and
the accuracy targets do not apply to it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Final

from anchoring.sim.scenarios.hard import HARD_BUILDERS
from anchoring.sim.scenarios.library import BASE_BUILDERS, Scenario

BUILDERS: Final[dict[str, Callable[[int], Scenario]]] = {**BASE_BUILDERS, **HARD_BUILDERS}
AMBIGUOUS: Final = frozenset({"replaced_lookalike", "moved_lookalike"})


def build(name: str, seed: int) -> Scenario:
    """The scenario ``name`` for ``seed``.

    Raises:
        KeyError: no scenario has that name.
    """
    try:
        builder = BUILDERS[name]
    except KeyError:
        raise KeyError(f"unknown scenario {name!r}; known: {', '.join(BUILDERS)}") from None
    return builder(seed)

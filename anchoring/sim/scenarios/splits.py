"""The evaluation protocol: scenario families and seeds split three ways.

* **train**: seeds 0-4,999, for fitting the match model;
* **tune**: seeds 5,000-9,999, for thresholds and tracker constants: read this while you
  change code;
* **test**: seeds from 10,000, reported and never looked at while changing code.

The families in :data:`TEST_ONLY` have no run in train or tune at all, so a model or a
constant cannot have been fitted to them, even by accident. Every scenario command takes a
split (default ``test``) and refuses a seed or a family that lies outside it; the split
is named next to every number the commands print.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable
from typing import Final


class Split(enum.StrEnum):
    TRAIN = "train"
    TUNE = "tune"
    TEST = "test"


class SplitError(ValueError):
    """A seed or a family that the split does not hold."""


SEED_RANGES: Final[dict[Split, range]] = {
    Split.TRAIN: range(0, 5_000),
    Split.TUNE: range(5_000, 10_000),
    Split.TEST: range(10_000, 2**31),
}

# Families never generated for train or tune (see the module docstring).
TEST_ONLY: Final = frozenset({"long_absence", "clutter"})


def split_of(seed: int) -> Split:
    """The split a seed belongs to.

    Raises:
        SplitError: a negative seed.
    """
    for split, seeds in SEED_RANGES.items():
        if seed in seeds:
            return split
    raise SplitError(f"seed {seed} belongs to no split (seeds are >= 0)")


def first_seed(split: Split) -> int:
    """Where a split's runs start when no seed is given."""
    return SEED_RANGES[split].start


def seeds(split: Split, runs: int, start: int | None = None) -> range:
    """``runs`` consecutive seeds of ``split`` from ``start`` (default: its first seed).

    Raises:
        SplitError: some of them lie outside the split.
    """
    start = first_seed(split) if start is None else start
    held = SEED_RANGES[split]
    if runs < 1 or start not in held or start + runs - 1 not in held:
        raise SplitError(
            f"seeds {start}-{start + runs - 1} are not all in the {split} split "
            f"(seeds {held.start}-{held.stop - 1})"
        )
    return range(start, start + runs)


def families(split: Split, names: Iterable[str]) -> tuple[str, ...]:
    """The families of ``names`` that ``split`` holds."""
    return tuple(n for n in names if split is Split.TEST or n not in TEST_ONLY)


def check_family(split: Split, name: str) -> None:
    """Refuse a test-only family in train or tune.

    Raises:
        SplitError: ``name`` appears only in the test split.
    """
    if name not in families(split, (name,)):
        raise SplitError(f"scenario {name!r} appears only in the test split")

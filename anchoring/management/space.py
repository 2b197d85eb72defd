"""The anchor space the manager writes to: the MongoDB store, or an in-memory one.

Both are a :class:`~anchoring.store.WorkingSet` — one implementation of validation, apply,
merge and listeners — over different commit logs. :class:`MemorySpace` keeps its log in
memory, for evaluations, benchmarks and simulations that need no persistence, and for
tests (several working sets can share one :class:`~anchoring.store.MemoryLog` with
``retain=True``, as several processes share one database).
"""

from __future__ import annotations

from collections.abc import Iterable

from anchoring.model import Anchor, symbol_number
from anchoring.store import MemoryLog, WorkingSet

AnchorSpace = WorkingSet
"""What anchor management writes to (``AnchorStore`` and ``MemorySpace`` are both one)."""


class MemorySpace(WorkingSet):
    """An in-memory anchor space.

    Args:
        history_limit: volatile-history entries kept per anchor.
        log: the log to share with other working sets (default: a private one).
        origin: this working set's name in the log.
    """

    def __init__(
        self, history_limit: int = 64, *, log: MemoryLog | None = None, origin: str | None = None
    ) -> None:
        super().__init__(log or MemoryLog(), history_limit=history_limit, origin=origin)

    @property
    def writes(self) -> int:
        """Commits this working set made."""
        return self.stats.commits

    def load(self, anchors: Iterable[Anchor]) -> None:
        """Bulk-load anchors (a simulated space) before anything listens to the space.

        The symbol numbers follow, so that new symbols never collide with loaded ones.
        Listeners are not called: attach managers afterwards (they index what is there).
        """
        items = list(anchors)
        self.index.put_many(items)
        for a in items:
            category, number = symbol_number(a.symbol)
            self._revs[a.symbol] = max(a.rev, self._revs.get(a.symbol, 0))
            self._numbers[category] = max(self._numbers.get(category, 0), number)

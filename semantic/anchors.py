"""What the semantic layer needs of the anchor working set, kept per category.

Requests are answered per category (never per anchor); the anchors shown as candidates are
each category's most recently seen ones. :class:`AnchorView` keeps, from the store's
in-memory index and its change listener:

* the categories present with their synsets and anchor counts (recomputed from the index's
  posting lists, O(categories), after a change);
* per category, the ``depth`` most recently seen symbols, computed once from the index
  (O(anchors of that category)) and dropped only when an anchor of that category changes.

So a request costs O(categories + candidates) whatever the size of the anchor space.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from dataclasses import dataclass

from anchoring.model import Anchor, symbol_number
from anchoring.store.batch import AnchorChange
from anchoring.store.index import AnchorIndex, AnchorQuery
from semantic.ranking import CategoryRef


@dataclass(frozen=True, slots=True)
class PresentCategories:
    """A snapshot of the categories present; ``version`` changes when the set changes."""

    version: int
    refs: tuple[CategoryRef, ...]
    counts: dict[str, int]

    @property
    def synsets(self) -> frozenset[str]:
        return frozenset(r.synset for r in self.refs)


def _recency(anchor: Anchor) -> tuple[float, str]:
    return (-anchor.last_seen, anchor.symbol)


class AnchorView:
    """Categories and recent anchors of an :class:`~anchoring.store.index.AnchorIndex`.

    Call :meth:`on_changes` with every batch of store changes (it is cheap: O(changes)).
    """

    def __init__(self, index_of: object, depth: int = 100) -> None:
        # ``index_of`` returns the store's current index: the store replaces its index
        # object when it reloads.
        self._index_of = index_of
        self.depth = depth
        self._dirty = True
        self._snapshot = PresentCategories(0, (), {})
        self._key: frozenset[tuple[str, str]] = frozenset()
        self._recent: dict[str, tuple[str, ...]] = {}
        self._cached_in: dict[str, str] = {}  # symbol -> category whose list holds it
        self.scanned = 0  # anchors visited to (re)build recent lists: the per-anchor work

    @property
    def index(self) -> AnchorIndex:
        index = self._index_of() if callable(self._index_of) else self._index_of
        assert isinstance(index, AnchorIndex)
        return index

    def present(self) -> PresentCategories:
        """The categories present now (synset-less categories are left out)."""
        if self._dirty:
            self._dirty = False
            infos = self.index.categories()
            refs = tuple(CategoryRef(i.category, i.synset) for i in infos if i.synset)
            counts = {i.category: i.count for i in infos}
            key = frozenset((r.category, r.synset) for r in refs)
            version = self._snapshot.version + (1 if key != self._key else 0)
            self._key = key
            self._snapshot = PresentCategories(version, refs, counts)
        return self._snapshot

    def recent(self, category: str, count: int) -> list[Anchor]:
        """Up to ``count`` anchors of ``category``, most recently seen first."""
        index = self.index
        if count > self.depth:
            found = index.find(AnchorQuery(category=category, limit=count))
            self.scanned += len(found)
            return found
        symbols = self._recent.get(category)
        if symbols is None:
            posting = index.symbols(AnchorQuery(category=category))
            anchors = [a for s in posting if (a := index.get(s)) is not None]
            self.scanned += len(anchors)
            top = heapq.nsmallest(self.depth, anchors, key=_recency)
            symbols = tuple(a.symbol for a in top)
            self._recent[category] = symbols
            for symbol in symbols:
                self._cached_in[symbol] = category
        out = []
        for symbol in symbols[:count]:
            anchor = index.get(symbol)
            if anchor is not None:
                out.append(anchor)
        return out

    def invalidate(self) -> None:
        self._dirty = True
        self._recent.clear()
        self._cached_in.clear()

    def on_changes(self, changes: Sequence[AnchorChange]) -> None:
        """Store listener: drop what the changes make stale."""
        self._dirty = True
        for change in changes:
            old = self._cached_in.pop(change.symbol, None)
            if old is not None:
                self._drop(old)
            if change.anchor is not None:
                self._drop(change.anchor.category)
            else:
                try:
                    category, _ = symbol_number(change.symbol)
                except ValueError:
                    continue
                self._drop(category)

    def _drop(self, category: str) -> None:
        symbols = self._recent.pop(category, None)
        if symbols:
            for symbol in symbols:
                if self._cached_in.get(symbol) == category:
                    del self._cached_in[symbol]

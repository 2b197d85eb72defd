"""What the semantic layer needs of the anchor working set, kept per category.

Requests are answered per category (never per anchor); the anchors shown as candidates are
each category's most recently seen ones. :class:`AnchorView` keeps, from the store's
in-memory index and its change listener:

* the categories present with their synsets and anchor counts (recomputed from the index's
  posting lists, O(categories), after a change);
* per category, the ``depth`` most recently seen symbols, computed once from the index
  (O(anchors of that category), at start: :meth:`SemanticLayer.warm`) and kept true by the
  change listener (an anchor seen again moves to the front, O(depth) a change), so that
  writes do not make a later request scan the category again. Only when removals leave a
  list shorter than a request asks for is it rebuilt.

So a request costs O(categories + candidates) whatever the size of the anchor space.
"""

from __future__ import annotations

import bisect
import heapq
from collections.abc import Sequence
from dataclasses import dataclass

from anchoring.model import Anchor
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


@dataclass(slots=True)
class _Recent:
    """A category's most recently seen anchors: ``keys`` (``_recency``) ascending.

    Always the true top of the category (a prefix of its anchors by recency): changes
    keep it so without a scan. ``complete`` when it holds every anchor of the category.
    """

    keys: list[tuple[float, str]]
    complete: bool

    def remove(self, symbol: str) -> None:
        for i, key in enumerate(self.keys):
            if key[1] == symbol:
                del self.keys[i]
                return

    def offer(self, key: tuple[float, str], depth: int) -> tuple[bool, str | None]:
        """Insert ``key`` where it belongs if that keeps the list a true top. Returns
        whether it is kept and the symbol that fell off the end, if any."""
        if not self.complete and (not self.keys or key > self.keys[-1]):
            # Older than every anchor kept: anchors left out may be newer, so its place is
            # unknown (and not needed: it is not among the most recent).
            return False, None
        bisect.insort(self.keys, key)
        if len(self.keys) > depth:
            self.complete = False
            fell = self.keys.pop()[1]
            return fell != key[1], fell
        return True, None


class AnchorView:
    """Categories and recent anchors of an :class:`~anchoring.store.index.AnchorIndex`.

    Call :meth:`on_changes` with every batch of store changes (it is cheap: O(changes x
    depth), never a scan).
    """

    def __init__(self, index_of: object, depth: int = 100) -> None:
        # ``index_of`` returns the store's current index: the store replaces its index
        # object when it reloads.
        self._index_of = index_of
        self.depth = depth
        self._dirty = True
        self._snapshot = PresentCategories(0, (), {})
        self._key: frozenset[tuple[str, str]] = frozenset()
        self._recent: dict[str, _Recent] = {}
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
        kept = self._recent.get(category)
        if kept is None or (len(kept.keys) < count and not kept.complete):
            kept = self._build(category)
        out = []
        for _, symbol in kept.keys[:count]:
            anchor = index.get(symbol)
            if anchor is not None:
                out.append(anchor)
        return out

    def _build(self, category: str) -> _Recent:
        """One scan of the category's anchors (first use, or after removals left fewer
        than were asked for)."""
        index = self.index
        old = self._recent.pop(category, None)
        if old is not None:
            for _, symbol in old.keys:
                if self._cached_in.get(symbol) == category:
                    del self._cached_in[symbol]
        posting = index.symbols(AnchorQuery(category=category))
        anchors = [a for s in posting if (a := index.get(s)) is not None]
        self.scanned += len(anchors)
        top = heapq.nsmallest(self.depth, anchors, key=_recency)
        kept = _Recent([_recency(a) for a in top], complete=len(anchors) <= self.depth)
        self._recent[category] = kept
        for anchor in top:
            self._cached_in[anchor.symbol] = category
        return kept

    def invalidate(self) -> None:
        self._dirty = True
        self._recent.clear()
        self._cached_in.clear()

    def on_changes(self, changes: Sequence[AnchorChange]) -> None:
        """Store listener: keep the recent lists true (an anchor seen again moves to the
        front of its category's list, a new one enters it, a deleted one leaves it)."""
        self._dirty = True
        for change in changes:
            old = self._cached_in.pop(change.symbol, None)
            if old is not None and (holder := self._recent.get(old)) is not None:
                holder.remove(change.symbol)
            anchor = change.anchor
            if anchor is None:
                continue
            target = self._recent.get(anchor.category)
            if target is None:
                continue  # built from the index when first asked for
            entered, fell = target.offer(_recency(anchor), self.depth)
            if entered:
                self._cached_in[anchor.symbol] = anchor.category
            if fell is not None and self._cached_in.get(fell) == anchor.category:
                del self._cached_in[fell]

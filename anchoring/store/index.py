"""The in-memory index of the anchor working set.

Hot paths (frame matching, ``/anchoring/find``, semantic requests) read this index and
never query MongoDB: on FerretDB every non-``_id`` query scans the collection. The
:class:`~anchoring.store.working_set.WorkingSet` is the only writer; it applies a change
here right after the commit is durable, so the index always equals the committed state.

Three structures, all kept in step on every write (no lazy re-sort after a write):

* per (field, value) a posting list in find order (:class:`SortedKeys`, most recently
  seen first), and one of the whole working set: a page of a one-constraint query is a
  slice of one of them;
* the cells (:mod:`anchoring.store.cells`): anchors grouped by their whole description.
  ``total`` and ``counts_by`` of any query are sums over its matching cells, and a page of
  a query with several constraints is a walk of its smallest posting or a merge of its
  cells (:mod:`anchoring.store.paging`);
* a cache of recent results, each valid until an anchor it matches is written.

So a find costs what its page and its cells need, never what its matches number.
"""

from __future__ import annotations

import contextlib
import math
from collections import defaultdict
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Final

from anchoring.model import Anchor, Description
from anchoring.store import cells as cell_counts
from anchoring.store.cells import AnchorKey, Cell, CellKey, CellTable, cell_key, key_entries
from anchoring.store.paging import page_keys
from anchoring.store.query import AnchorQuery, Field
from anchoring.store.sorted_keys import SortedKeys

__all__ = ["AnchorIndex", "AnchorQuery", "CategoryInfo", "Field", "VolumeStatistics"]


@dataclass(frozen=True, slots=True)
class CategoryInfo:
    """A category present in the anchor space."""

    category: str
    synset: str
    count: int


@dataclass(frozen=True, slots=True)
class VolumeStatistics:
    """Count, mean and standard deviation of anchor bounding-box volumes (m³).

    ``log_mean`` / ``log_std`` are over ``ln(volume)``: grocery volumes span four orders
    of magnitude, so size predicates may prefer z-scores of the log.
    """

    count: int
    mean: float
    std: float
    log_mean: float
    log_std: float


Entry = tuple[Field, str]
_ALL: Final = (Field.CATEGORY, "\x00all")  # results of queries without constraints are filed here
_RESULT_CACHE: Final = 4096


class _Moments:
    """Running sums of a quantity over a multiset that supports removal."""

    __slots__ = ("n", "s1", "s2")

    def __init__(self) -> None:
        self.n = 0
        self.s1 = 0.0
        self.s2 = 0.0

    def add(self, x: float, sign: int) -> None:
        self.n += sign
        self.s1 += sign * x
        self.s2 += sign * x * x

    def mean_std(self) -> tuple[float, float]:
        if self.n <= 0:
            return 0.0, 0.0
        mean = self.s1 / self.n
        var = max(self.s2 / self.n - mean * mean, 0.0)
        return mean, math.sqrt(var)


class AnchorIndex:
    """The working set: anchors by symbol, ordered postings, cells, merged-symbol aliases.

    Args:
        result_cache: how many search results are remembered (0: none, as benchmarks of
            the search itself want).
    """

    def __init__(self, result_cache: int = _RESULT_CACHE) -> None:
        self._result_cache = result_cache
        self._anchors: dict[str, Anchor] = {}
        self._aliases: dict[str, str] = {}
        self._keys: dict[str, AnchorKey] = {}  # symbol → its place in find order and cell
        self._cells = CellTable()
        self._ordered: dict[Field, dict[str, SortedKeys[AnchorKey]]] = {f: {} for f in Field}
        self._all: SortedKeys[AnchorKey] = SortedKeys()
        # False while a bulk load defers the ordered lists (postings and cell members):
        # they are then rebuilt at once, by sorting, before the next read.
        self._in_order = True
        self._by_description: dict[Description, set[str]] = defaultdict(set)
        # Results of recent searches, each valid until an anchor it matches is written.
        # Every cached query is filed under one of its constraints (``_ALL`` when it has
        # none): only an anchor with that field value can match it, so a write checks the
        # queries filed under the anchor's own values instead of clearing them all.
        self._results: dict[AnchorQuery, tuple[list[Anchor], int]] = {}
        self._filed: dict[Entry, dict[AnchorQuery, tuple[Entry, ...]]] = defaultdict(dict)
        self._matched: tuple[int, tuple[Entry, ...], set[Cell]] | None = None
        self._version = 0
        self._category_synset: dict[str, str] = {}
        self._volume = _Moments()
        self._log_volume = _Moments()

    # -- reads ---------------------------------------------------------------------------

    @property
    def cells(self) -> int:
        """How many distinct descriptions (cells) the anchors have."""
        self._ensure_order()
        return len(self._cells)

    @property
    def version(self) -> int:
        """A number that changes on every write: answers derived from the working set can be
        remembered until it changes."""
        return self._version

    def __len__(self) -> int:
        return len(self._anchors)

    def __contains__(self, symbol: object) -> bool:
        return symbol in self._anchors

    def __iter__(self) -> Iterator[Anchor]:
        return iter(self._anchors.values())

    def get(self, symbol: str) -> Anchor | None:
        """Return the anchor with ``symbol``, following merges (old ids stay valid)."""
        anchor = self._anchors.get(symbol)
        if anchor is None and symbol in self._aliases:
            anchor = self._anchors.get(self._aliases[symbol])
        return anchor

    def resolve(self, symbol: str) -> str:
        """Return the current symbol of an anchor that may have been merged."""
        return self._aliases.get(symbol, symbol)

    def symbols(self, query: AnchorQuery) -> set[str] | frozenset[str]:
        """Return the symbols matching every constraint of ``query`` (unordered, unpaged)."""
        constraints = query.constraints()
        if not constraints:
            return frozenset(self._anchors)
        return {key[1] for cell in self._matching(constraints) for key in cell.members}

    def find(self, query: AnchorQuery) -> list[Anchor]:
        """Return the anchors matching ``query``, most recently seen first, paged."""
        return self.search(query)[0]

    def search(self, query: AnchorQuery) -> tuple[list[Anchor], int]:
        """Return the page of anchors matching ``query`` and the number of all matches.

        The result is remembered until an anchor it matches is written (or leaves it);
        callers must not mutate the list.
        """
        hit = self._results.get(query)
        if hit is not None:
            return hit
        constraints = query.constraints()
        result = self._search(query, constraints)
        if not self._result_cache:
            return result
        if len(self._results) >= self._result_cache:
            self._results.clear()
            self._filed.clear()
        self._results[query] = result
        self._filed[constraints[0] if constraints else _ALL][query] = constraints
        return result

    def _search(
        self, query: AnchorQuery, constraints: tuple[Entry, ...]
    ) -> tuple[list[Anchor], int]:
        self._ensure_order()
        start = query.offset
        stop = None if query.limit is None else start + query.limit
        if not constraints:
            keys, total = self._all.slice(start, stop), len(self._anchors)
        elif len(constraints) == 1:
            field_, value = constraints[0]
            posting = self._ordered[field_].get(value)
            if posting is None:
                return [], 0
            keys, total = posting.slice(start, stop), len(posting)
        else:
            cells = self._matching(constraints)
            total = cell_counts.total(cells)
            if not total:
                return [], 0
            driver = min((self._ordered[f][v] for f, v in constraints), key=len)
            keys = page_keys(driver, cells, total=total, start=start, stop=stop)
        return [key[3] for key in keys], total

    def _matching(self, constraints: tuple[Entry, ...]) -> set[Cell]:
        """The cells matching ``constraints`` (remembered for the next call on the same
        version: ``find`` with ``counts_by`` asks twice)."""
        self._ensure_order()
        memo = self._matched
        if memo is not None and memo[0] == self._version and memo[1] == constraints:
            return memo[2]
        cells = self._cells.matching(constraints)
        self._matched = (self._version, constraints, cells)
        return cells

    def count(self, query: AnchorQuery) -> int:
        """How many anchors match ``query`` (its paging ignored)."""
        constraints = query.constraints()
        if not constraints:
            return len(self._anchors)
        return cell_counts.total(self._matching(constraints))

    def facet(self, query: AnchorQuery, field_: Field) -> dict[str, int]:
        """How many anchors matching ``query`` have each value of ``field_`` (zeros left
        out), largest first: a sum over the query's cells, not a pass over the anchors."""
        constraints = query.constraints()
        if constraints:
            counts: Mapping[str, int] = cell_counts.counts(self._matching(constraints), field_)
        else:
            counts = self.values(field_)
        return dict(
            sorted(((v, n) for v, n in counts.items() if n), key=lambda vn: (-vn[1], vn[0]))
        )

    def by_description(self, description: Description) -> set[str] | frozenset[str]:
        """Symbols with exactly this ``{class, color, size}`` (the compound-index lookup)."""
        return self._by_description.get(description, _EMPTY)

    def values(self, field_: Field) -> Mapping[str, int]:
        """Distinct values of ``field_`` with their anchor counts."""
        self._ensure_order()
        return {v: len(keys) for v, keys in self._ordered[field_].items()}

    def categories(self) -> list[CategoryInfo]:
        """Categories present, with their synset and anchor count, most frequent first."""
        infos = [
            CategoryInfo(c, self._category_synset.get(c, ""), n)
            for c, n in self.values(Field.CATEGORY).items()
            if n
        ]
        infos.sort(key=lambda i: (-i.count, i.category))
        return infos

    def synsets(self) -> Mapping[str, int]:
        """Synsets of the categories present, with their anchor counts."""
        return self.values(Field.SYNSET)

    def volume_statistics(self) -> VolumeStatistics:
        mean, std = self._volume.mean_std()
        log_mean, log_std = self._log_volume.mean_std()
        return VolumeStatistics(self._volume.n, mean, std, log_mean, log_std)

    # -- writes (called by the working set only, after the commit is durable) ------------

    def put(self, anchor: Anchor) -> Anchor | None:
        """Insert or replace ``anchor``; return the anchor it replaced, if any."""
        symbol = anchor.symbol
        old = self._anchors.get(symbol)
        cell = self._cells.cell(cell_key(anchor))
        key: AnchorKey = (_order_time(anchor), symbol, cell, anchor)
        self._version += 1
        self._forget_results(cell.key)
        self._anchors[symbol] = anchor
        if old is None:
            self._link(key)
        else:
            old_key = self._keys[symbol]
            if old_key[2] is not cell:
                self._forget_results(old_key[2].key)
            self._unlink(old_key)
            self._link(key)
            # Only now: the cell left empty may be the one just filled again.
            self._discard_if_empty(old_key[2])
            self._account(old, -1)
        self._account(anchor, +1)
        for alias in anchor.merged:
            self._aliases[alias] = symbol
        return old

    def put_many(self, anchors: Iterable[Anchor]) -> None:
        """:meth:`put` each anchor; into an empty index as one bulk load."""
        bulk: contextlib.AbstractContextManager[None] = (
            contextlib.nullcontext() if self._anchors else self.bulk()
        )
        with bulk:
            for anchor in anchors:
                self.put(anchor)

    def remove(self, symbol: str, *, merged_into: str | None = None) -> Anchor | None:
        """Remove an anchor; with ``merged_into`` its symbol stays an alias of the keeper."""
        old = self._anchors.pop(symbol, None)
        if old is not None:
            self._version += 1
            key = self._keys.pop(symbol)
            self._forget_results(key[2].key)
            self._unlink(key)
            self._discard_if_empty(key[2])
            self._account(old, -1)
        for alias, target in list(self._aliases.items()):
            if target == symbol:
                if merged_into is None:
                    del self._aliases[alias]
                else:
                    self._aliases[alias] = merged_into
        if merged_into is not None:
            self._aliases[symbol] = merged_into
        return old

    @contextlib.contextmanager
    def bulk(self) -> Iterator[None]:
        """Defer the ordered lists during many writes (loading a working set): they are
        rebuilt by sorting once at the end instead of one insertion per anchor and field."""
        self._in_order = False
        try:
            yield
        finally:
            self._ensure_order()

    def _link(self, key: AnchorKey) -> None:
        self._keys[key[1]] = key
        if not self._in_order:
            return
        cell = key[2]
        cell.add(key)
        self._all.add(key)
        ordered = self._ordered
        for field_, value in key_entries(cell.key):
            posting = ordered[field_].get(value)
            if posting is None:
                posting = ordered[field_][value] = SortedKeys()
            posting.add(key)

    def _unlink(self, key: AnchorKey) -> None:
        """Take ``key`` out of every ordered list (the caller drops it from ``_keys`` and
        discards its cell if that is left empty)."""
        if not self._in_order:
            return
        cell = key[2]
        cell.remove(key)
        self._all.remove(key)
        ordered = self._ordered
        for field_, value in key_entries(cell.key):
            posting = ordered[field_][value]
            posting.remove(key)
            if not posting:
                del ordered[field_][value]

    def _discard_if_empty(self, cell: Cell) -> None:
        # During a bulk load cell sizes are not kept: the rebuild drops the empty cells.
        if self._in_order:
            self._cells.discard_if_empty(cell)

    def _ensure_order(self) -> None:
        """Rebuild the ordered lists after a bulk load: each cell's members sorted once,
        then each posting as the sorted concatenation of its cells (sorted runs, which the
        sort merges in linear time)."""
        if self._in_order:
            return
        members: dict[Cell, list[AnchorKey]] = defaultdict(list)
        for key in self._keys.values():
            members[key[2]].append(key)
        postings: dict[Entry, list[AnchorKey]] = defaultdict(list)
        everything: list[AnchorKey] = []
        for cell in list(self._cells):
            ordered = members.get(cell)
            if not ordered:
                cell.reset(SortedKeys())
                self._cells.discard_if_empty(cell)
                continue
            ordered.sort()
            cell.reset(SortedKeys.from_sorted(ordered))
            everything.extend(ordered)
            for entry in key_entries(cell.key):
                postings[entry].extend(ordered)
        everything.sort()
        self._all = SortedKeys.from_sorted(everything)
        self._ordered = {f: {} for f in Field}
        for (field_, value), ordered in postings.items():
            ordered.sort()
            self._ordered[field_][value] = SortedKeys.from_sorted(ordered)
        self._in_order = True

    def _forget_results(self, cell_key_: CellKey) -> None:
        """Drop the remembered searches that an anchor of this cell matches (called with
        its cell before and after a write); the others cannot change."""
        filed = self._filed
        if not filed:
            return
        entries = set(key_entries(cell_key_))
        for key in (*entries, _ALL):
            queries = filed.get(key)
            if not queries:
                continue
            # A query matches when every one of its constraints is among the anchor's values.
            stale = [q for q, wanted in queries.items() if entries.issuperset(wanted)]
            for query in stale:
                del queries[query]
                del self._results[query]
            if not queries:
                del filed[key]

    def _account(self, anchor: Anchor, sign: int) -> None:
        """Keep the description lookup, category synsets and volume moments in step."""
        desc = anchor.description
        if sign > 0:
            self._by_description[desc].add(anchor.symbol)
            if anchor.synset:
                self._category_synset[anchor.category] = anchor.synset
        else:
            symbols = self._by_description.get(desc)
            if symbols is not None:
                symbols.discard(anchor.symbol)
                if not symbols:
                    del self._by_description[desc]
        volume = anchor.volume
        if volume > 0.0:
            self._volume.add(volume, sign)
            self._log_volume.add(math.log(volume), sign)


_EMPTY: Final[frozenset[str]] = frozenset()


def _order_time(anchor: Anchor) -> float:
    """The first element of an anchor's key (most recent first); a ``NaN`` time sorts as
    the oldest (it must compare equal to itself, or its key could not be found again)."""
    t = anchor.last_seen
    return math.inf if math.isnan(t) else -t

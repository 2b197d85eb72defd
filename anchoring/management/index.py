"""The matching index: look-alikes by description, nearest first, for a whole frame at once.

The symbolic pre-filter asks "which anchors are ``{class, color, size}`` like this percept,
and which of them are near it?". :class:`MatchIndex` answers for all the requests of a
frame with a few numpy calls, in time that grows with the look-alikes near the percepts,
not with the anchor space. Every anchor has a *slot* (a row of the index's arrays: position,
key ids) and sits in one spatial bucket per :class:`Kind` of key:

* ``DESCRIPTION`` ``(class, color, size)`` — the exact pre-filter;
* ``CLASS_COLOR`` ``(class, color)`` — the any-size relaxation;
* ``CLASS`` — the any-colour relaxation;
* ``LOOK`` ``(color, size)`` — the any-class relaxation;
* ``ALL`` — neighbours whatever their description.

A bucket is the cube of side ``2 r`` (``r`` the search radius of its kind) that holds an
anchor, keyed by one int64 (key id and bucket coordinates), so that the ball of radius ``r``
around a percept touches 1 to 8 buckets. A query gathers them for all its requests at once
and keeps what lies within ``r``; for a key with at most ``far`` anchors in the whole space
(a rare look, or a table-top space) it takes all of them, wherever they are (an object moved
while out of view). Buckets hold numpy arrays of slots, so updates are O(bucket) and a
re-observation that stays in its bucket costs no bucket change at all.

The attribute rows the similarity vectors need (unit histogram, f-sum, class codes...) are
made on first use and kept in a bounded :class:`~anchoring.management.rows.RowCache`, so a
robot that re-sees the same place reuses them; a new anchor version rewrites its row.

It is fed by the store's change listener (:meth:`apply`), so it always describes the
acknowledged anchor space; :meth:`rebuild` loads it from an :class:`AnchorIndex`.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable, Mapping, Sequence
from enum import IntEnum
from typing import Final

import numpy as np
from numpy.typing import NDArray

from anchoring.management.rows import RowCache
from anchoring.management.state import anchor_classes
from anchoring.matching.features import CodedBlock
from anchoring.model import Anchor, Description, Vec3
from anchoring.store import AnchorChange, AnchorIndex

Cell = tuple[int, int, int]
Ints = NDArray[np.int64]
Slots = NDArray[np.int32]
Floats = NDArray[np.float64]


class Kind(IntEnum):
    """The keys anchors are bucketed by."""

    DESCRIPTION = 0
    CLASS_COLOR = 1
    CLASS = 2
    LOOK = 3
    ALL = 4


_KINDS: Final = len(Kind)
_BITS: Final = 14  # per bucket coordinate; coordinates wrap (harmless: distances are exact)
_OFFSET: Final = 1 << (_BITS - 1)
_MASK: Final = (1 << _BITS) - 1
_KEY_BITS: Final = 63 - 3 - 3 * _BITS  # 3 bits of kind, then the key id, then the bucket
_MAX_KEYS: Final = 1 << _KEY_BITS  # key ids per kind (262,144)
_NO_SLOTS: Final = np.zeros(0, np.int32)


def _encode(keys: Ints, buckets: Ints) -> Ints:
    """Bucket codes of kind-qualified ``keys`` ``(...,)`` and bucket coordinates ``(..., 3)``."""
    b = (buckets + _OFFSET) & _MASK
    out: Ints = (((keys << _BITS | b[..., 0]) << _BITS | b[..., 1]) << _BITS) | b[..., 2]
    return out


def _encode_one(key: int, x: float, y: float, z: float, side: float) -> int:
    """:func:`_encode` of one position (the same floor and bit operations)."""
    bx = (math.floor(x / side) + _OFFSET) & _MASK
    by = (math.floor(y / side) + _OFFSET) & _MASK
    bz = (math.floor(z / side) + _OFFSET) & _MASK
    return (((key << _BITS | bx) << _BITS | by) << _BITS) | bz


def qualified(kind: int, key: int) -> int:
    """A key id made unique across kinds (the part of a bucket code before the bucket)."""
    return kind << _KEY_BITS | key


class _Vocab:
    """Hashable → dense id."""

    __slots__ = ("ids",)

    def __init__(self) -> None:
        self.ids: dict[Hashable, int] = {}

    def id(self, key: Hashable) -> int:
        k = self.ids.get(key)
        if k is None:
            k = self.ids[key] = len(self.ids)
            if k >= _MAX_KEYS:
                raise OverflowError("too many distinct anchor descriptions for the match index")
        return k

    def get(self, key: Hashable) -> int:
        return self.ids.get(key, -1)


class MatchIndex:
    """Look-alike and neighbour lookups of the working set (see the module docs).

    Args:
        cell: the length unit of the index, metres: neighbours are looked for within
            ``radius_cells`` cells, and how many anchors share a position's cells tells
            how dense the space is there.
        rings: look-alikes are searched within ``rings * cell`` metres.
        far: keys with at most this many anchors are searched whatever the distance.
        row_capacity: attribute rows kept for scoring (about 2 KB each).
    """

    def __init__(
        self, cell: float = 0.1, *, rings: int = 3, far: int = 48, row_capacity: int = 16_384
    ) -> None:
        self.cell = cell
        self.radius = rings * cell
        self.far = far
        self.row_capacity = row_capacity
        self.source: AnchorIndex | None = None
        self._clear()

    # -- state -----------------------------------------------------------------------------

    def _clear(self) -> None:
        self._slot: dict[str, int] = {}
        self._symbols: list[str | None] = []
        self._anchors: list[Anchor | None] = []
        self._free: list[int] = []
        cap = 1024
        self._pos: Floats = np.zeros((cap, 3))
        self._keys = np.full((cap, _KINDS), -1, np.int64)  # key id per kind
        self._attr = np.full((cap, 3), -1, np.int64)  # class, colour, size ids
        self._buckets: dict[int, Slots] = {}  # bucket code → slots
        self._members: dict[int, Slots] = {}  # qualified key → slots, for small keys
        self._counts: list[Ints] = [np.zeros(64, np.int64) for _ in range(_KINDS)]
        self.class_vocab: dict[str, int] = {}  # shared with the coded attribute rows
        self._colors = _Vocab()
        self._sizes = _Vocab()
        self._vocab = [_Vocab() for _ in range(_KINDS)]
        self.side = np.array([2.0 * self.radius] * (_KINDS - 1) + [2.0 * self.cell])
        self._sides = self.side.tolist()
        self.row_cache = RowCache(self.row_capacity, self.class_vocab)
        self.row_cache.grow_slots(cap)

    def __len__(self) -> int:
        return len(self._slot)

    @property
    def slot_capacity(self) -> int:
        """Slots are below this."""
        return len(self._pos)

    def _grow(self, need: int) -> None:
        cap = len(self._pos)
        if need <= cap:
            return
        new = max(need, 2 * cap)
        self._pos = np.concatenate([self._pos, np.zeros((new - cap, 3))])
        self._keys = np.concatenate([self._keys, np.full((new - cap, _KINDS), -1, np.int64)])
        self._attr = np.concatenate([self._attr, np.full((new - cap, 3), -1, np.int64)])
        self.row_cache.grow_slots(new)

    def _class_id(self, category: str) -> int:
        k = self.class_vocab.get(category)
        if k is None:
            k = self.class_vocab[category] = len(self.class_vocab)
        return k

    def _key_ids(self, anchor: Anchor) -> tuple[tuple[int, int, int], tuple[int, ...]]:
        c = self._class_id(anchor.category)
        col = self._colors.id(anchor.color)
        siz = self._sizes.id(anchor.size)
        v = self._vocab
        if c >= _MAX_KEYS:
            raise OverflowError("too many distinct classes for the match index")
        keys = (
            v[Kind.DESCRIPTION].id((c, col, siz)),
            v[Kind.CLASS_COLOR].id((c, col)),
            c,  # a CLASS key is the class id itself
            v[Kind.LOOK].id((col, siz)),
            0,
        )
        for kind, k in enumerate(keys):
            counts = self._counts[kind]
            if k >= len(counts):
                self._counts[kind] = np.concatenate([counts, np.zeros(len(counts) + k, np.int64)])
        return (c, col, siz), keys

    def _code(self, kind: int, key: int, x: float, y: float, z: float) -> int:
        return _encode_one(qualified(kind, key), x, y, z, self._sides[kind])

    # -- maintenance -----------------------------------------------------------------------

    def rebuild(self, index: AnchorIndex) -> None:
        """Index every anchor of ``index`` (and remember it as the source)."""
        self._clear()
        self.source = index
        self.put_many(index)

    def put(self, anchor: Anchor) -> None:
        """Index ``anchor`` (a new one, or a new version of an indexed one)."""
        s = self._slot.get(anchor.symbol)
        attr, keys = self._key_ids(anchor)
        x, y, z = (float(v) for v in anchor.position)
        if s is None:
            s = self._free.pop() if self._free else len(self._symbols)
            if s == len(self._symbols):
                self._symbols.append(None)
                self._anchors.append(None)
            self._grow(s + 1)
            self._slot[anchor.symbol] = s
            self._symbols[s] = anchor.symbol
            self._keys[s] = keys
            for kind, k in enumerate(keys):
                self._count_add(kind, k, s)
                self._bucket_add(self._code(kind, k, x, y, z), s)
        else:
            ox, oy, oz = (float(v) for v in self._pos[s])
            old = [int(k) for k in self._keys[s]]
            self._keys[s] = keys
            for kind, (k0, k1) in enumerate(zip(old, keys, strict=True)):
                if k0 != k1:
                    self._count_add(kind, k1, s)
                    self._count_remove(kind, k0, s)
                c0 = self._code(kind, k0, ox, oy, oz)
                c1 = self._code(kind, k1, x, y, z)
                if c0 != c1:
                    self._bucket_remove(c0, s)
                    self._bucket_add(c1, s)
        self._anchors[s] = anchor
        self._pos[s] = (x, y, z)
        self._attr[s] = attr
        self.row_cache.invalidate(s)

    def remove(self, symbol: str) -> None:
        """Forget ``symbol`` (no error if it is not indexed)."""
        s = self._slot.pop(symbol, None)
        if s is None:
            return
        x, y, z = (float(v) for v in self._pos[s])
        old = [int(k) for k in self._keys[s]]
        self._keys[s] = -1
        for kind, k in enumerate(old):
            self._count_remove(kind, k, s)
            self._bucket_remove(self._code(kind, k, x, y, z), s)
        self._symbols[s] = None
        self._anchors[s] = None
        self._attr[s] = -1
        self.row_cache.invalidate(s)
        self._free.append(s)

    def apply(self, changes: Sequence[AnchorChange]) -> None:
        """Follow the store's acknowledged changes (its listener interface)."""
        for change in changes:
            if change.anchor is None:
                self.remove(change.symbol)
            else:
                self.put(change.anchor)

    __call__ = apply

    def put_many(self, anchors: Iterable[Anchor]) -> None:
        """Index many anchors; into an empty index in a few vectorised passes."""
        items = list(anchors)
        if self._slot or len({a.symbol for a in items}) != len(items):
            for anchor in items:
                self.put(anchor)
            return
        n = len(items)
        self._grow(n)
        self._slot = {a.symbol: i for i, a in enumerate(items)}
        self._symbols = [a.symbol for a in items]
        self._anchors = list(items)
        self._free = []
        if not n:
            return
        ids = [self._key_ids(a) for a in items]
        self._attr[:n] = [a for a, _ in ids]
        self._keys[:n] = [k for _, k in ids]
        self._pos[:n] = [a.position for a in items]
        self.row_cache.clear()
        slots = np.arange(n, dtype=np.int32)
        self._buckets = {}
        self._members = {}
        for kind in range(_KINDS):
            keys = self._keys[:n, kind]
            self._counts[kind] = np.bincount(keys, minlength=len(self._counts[kind]))
            qkeys = qualified(kind, 0) | keys
            buckets = np.floor(self._pos[:n] / self._sides[kind]).astype(np.int64)
            self._buckets.update(_group(_encode(qkeys, buckets), slots))
            if kind != Kind.ALL:
                members = _group(qkeys, slots)
                self._members.update((k, v) for k, v in members.items() if len(v) <= 2 * self.far)

    def _count_add(self, kind: int, key: int, slot: int) -> None:
        counts = self._counts[kind]
        counts[key] += 1
        if kind == Kind.ALL:
            return
        # A key's members are listed while it is small (at most 2 far anchors); once it
        # grows past that it is searched by bucket only, until it shrinks to far again.
        q = qualified(kind, key)
        have = self._members.get(q)
        if have is not None:
            if counts[key] > 2 * self.far:
                del self._members[q]
            else:
                self._members[q] = np.append(have, np.int32(slot))
        elif counts[key] == 1:
            self._members[q] = np.array([slot], np.int32)

    def _count_remove(self, kind: int, key: int, slot: int) -> None:
        counts = self._counts[kind]
        counts[key] -= 1
        if kind == Kind.ALL:
            return
        q = qualified(kind, key)
        have = self._members.get(q)
        if have is not None:
            rest = have[have != slot]
            if len(rest):
                self._members[q] = rest
            else:
                del self._members[q]
        elif 0 < counts[key] <= self.far:  # shrunk back to a small key: list it again
            n = len(self._symbols)
            self._members[q] = np.flatnonzero(self._keys[:n, kind] == key).astype(np.int32)

    def _bucket_add(self, code: int, slot: int) -> None:
        have = self._buckets.get(code)
        self._buckets[code] = (
            np.array([slot], np.int32) if have is None else np.append(have, np.int32(slot))
        )

    def _bucket_remove(self, code: int, slot: int) -> None:
        have = self._buckets.get(code)
        if have is None:
            return
        rest = have[have != slot]
        if len(rest):
            self._buckets[code] = rest
        else:
            del self._buckets[code]

    # -- frame queries ---------------------------------------------------------------------

    def key_ids(self, kind: Kind, keys: Sequence[Hashable]) -> Ints:
        """Ids of ``keys`` of ``kind`` (``-1`` for keys no anchor ever had).

        Keys are tuples of ids (:meth:`class_id`, :meth:`color_id`, :meth:`size_id`):
        ``(class, color, size)``, ``(class, color)``, ``(color, size)``; a ``CLASS`` key is
        the class id itself.
        """
        if kind is Kind.CLASS:
            return np.array(keys, dtype=np.int64)
        get = self._vocab[kind].ids.get
        return np.array([get(k, -1) for k in keys], dtype=np.int64)

    def class_id(self, category: str) -> int:
        return self.class_vocab.get(category, -1)

    def color_id(self, color: str) -> int:
        return self._colors.get(color)

    def size_id(self, size: str) -> int:
        return self._sizes.get(size)

    def sizes_of(self, slots: Slots) -> Ints:
        """The size ids of ``slots``."""
        out: Ints = self._attr[slots, 2]
        return out

    def symbol(self, slot: int) -> str:
        symbol = self._symbols[slot]
        assert symbol is not None, "a freed slot"
        return symbol

    def symbols(self, slots: Iterable[int]) -> list[str]:
        names = self._symbols
        out = [names[s] for s in slots]
        assert None not in out, "a freed slot"
        return out  # type: ignore[return-value]

    def slot(self, symbol: str) -> int:
        """The slot of ``symbol``, ``-1`` if it is not indexed."""
        return self._slot.get(symbol, -1)

    def dense(self, points: Floats, limit: int) -> NDArray[np.bool_]:
        """Whether at least ``4 limit`` anchors share a cell around each point, on average.

        Measured on the point's ``ALL`` bucket (``2 cell`` side, 8 cells), as in a simulated
        store room: there proximity no longer tells objects apart.
        """
        side = self._sides[Kind.ALL]
        q = np.full(len(points), qualified(Kind.ALL, 0), np.int64)
        codes = _encode(q, np.floor(points / side).astype(np.int64)).tolist()
        buckets = self._buckets
        sizes = np.array([len(buckets.get(c, _NO_SLOTS)) for c in codes], np.int64)
        out: NDArray[np.bool_] = sizes >= 32 * limit
        return out

    def near(
        self,
        kinds: Ints,
        keys: Ints,
        points: Floats,
        radius: Floats,
        far: NDArray[np.bool_],
    ) -> tuple[NDArray[np.intp], Slots, Floats]:
        """Anchors of key ``keys[r]`` of kind ``kinds[r]`` within ``radius[r]`` of ``points[r]``.

        Where ``far[r]``, a key with at most :attr:`far` anchors yields all of them, whatever
        their distance. Every request is complete for any radius; one of at most half the
        kind's bucket side touches at most 8 buckets.

        Args:
            kinds: ``(R,)`` :class:`Kind` values.
            keys: ``(R,)`` key ids (``-1``: no anchor has it; the request yields nothing).
            points: ``(R, 3)`` positions, metres.
            radius: ``(R,)`` metres.
            far: ``(R,)`` bool.

        Returns:
            Request index ``(G,)``, slot ``(G,)`` and distance ``(G,)`` of every hit, unsorted.
        """
        ok = keys >= 0
        q = kinds << _KEY_BITS | keys
        # a small key (its members are listed, at most `far` of them): all its anchors
        members = self._members
        lens = np.array([len(members.get(x, _BIG)) for x in q.tolist()], np.int64)
        small = ok & far & (lens <= self.far)
        rs = np.flatnonzero(small)
        parts = [members[x] for x in q[rs].tolist()]
        counts = lens[rs].tolist()
        n_far = int(lens[rs].sum())
        rb = np.flatnonzero(ok & ~small)
        if len(rb):
            side = self.side[kinds[rb]][:, None]
            rad = radius[rb][:, None]
            pts = points[rb]
            lo = np.floor((pts - rad) / side).astype(np.int64)
            hi = np.floor((pts + rad) / side).astype(np.int64)
            span = int((hi - lo).max()) + 1
            grid = _GRID2 if span == 2 else np.indices((span,) * 3).reshape(3, -1).T
            cube = lo[:, None, :] + grid[None]
            rr, cc = np.nonzero((cube <= hi[:, None, :]).all(axis=2))
            codes = _encode(q[rb][rr], cube[rr, cc]).tolist()
            buckets = self._buckets
            got = [(j, b) for j, c in enumerate(codes) if (b := buckets.get(c)) is not None]
            if got:
                rs = np.concatenate([rs, rb[rr[[j for j, _ in got]]]])
                parts.extend(b for _, b in got)
                counts.extend(len(b) for _, b in got)
        if not parts:
            return np.zeros(0, np.intp), _NO_SLOTS, np.zeros(0)
        req = np.repeat(rs, counts)
        slots = np.concatenate(parts)
        d = self._pos[slots] - points[req]
        dist = np.sqrt(np.einsum("ij,ij->i", d, d))
        if len(slots) > n_far:
            keep = dist <= radius[req]
            keep[:n_far] = True
            if not keep.all():
                req, slots, dist = req[keep], slots[keep], dist[keep]
        return req, slots, dist

    # -- attribute rows --------------------------------------------------------------------

    def rows_of(self, slots: Slots) -> NDArray[np.intp]:
        """Rows of :meth:`row_block` for ``slots``, made where missing (one batch)."""
        return self.row_cache.rows(slots, self._anchors, self._pos)

    def row_block(self) -> CodedBlock:
        """The cached attribute rows (index them with :meth:`rows_of`)."""
        return self.row_cache.block

    def nbytes(self) -> int:
        """Bytes held in the index's numpy arrays (slots, buckets, rows; not the anchors)."""
        total = sum(a.nbytes for a in (self._pos, self._keys, self._attr))
        total += sum(b.nbytes for b in self._buckets.values())
        total += sum(b.nbytes for b in self._members.values())
        return int(total) + self.row_cache.nbytes()

    # -- single lookups (the same search, one request) ---------------------------------------

    def descriptions(self, category: str) -> list[Description]:
        """Descriptions present for ``category``, most anchors first."""
        c = self.class_vocab.get(category)
        if c is None:
            return []
        counts = self._counts[Kind.DESCRIPTION]
        colors = {v: k for k, v in self._colors.ids.items()}
        sizes = {v: k for k, v in self._sizes.ids.items()}
        found: list[tuple[int, Description]] = []
        for key, i in self._vocab[Kind.DESCRIPTION].ids.items():
            assert isinstance(key, tuple)
            cls, col, siz = key
            if cls == c and counts[i] > 0:
                desc = Description(category, str(colors[col]), str(sizes[siz]))
                found.append((int(counts[i]), desc))
        found.sort(key=lambda cd: -cd[0])
        return [d for _, d in found]

    def count(self, description: Description) -> int:
        k = self._description_key(description)
        return int(self._counts[Kind.DESCRIPTION][k]) if k >= 0 else 0

    def _description_key(self, d: Description) -> int:
        return self._vocab[Kind.DESCRIPTION].get(
            (self.class_id(d.category), self.color_id(d.color), self.size_id(d.size))
        )

    def _nearest(
        self,
        kind: Kind,
        key: int,
        position: Vec3,
        limit: int,
        *,
        out: list[str],
        seen: set[str],
        radius: float | None = None,
        far: bool = True,
    ) -> None:
        if key < 0 or limit <= 0:
            return
        _, slots, dist = self.near(
            np.array([int(kind)]),
            np.array([key]),
            np.array([position], dtype=np.float64),
            np.array([self.radius if radius is None else radius]),
            np.array([far]),
        )
        taken = 0
        for k in np.lexsort((slots, dist)).tolist():
            s = self.symbol(int(slots[k]))
            if s in seen:
                continue
            seen.add(s)
            out.append(s)
            taken += 1
            if taken >= limit:
                break

    def look_alikes(
        self, description: Description, position: Vec3, limit: int, out: list[str], seen: set[str]
    ) -> None:
        """Append the ``limit`` anchors with ``description`` nearest to ``position``."""
        key = self._description_key(description)
        self._nearest(Kind.DESCRIPTION, key, position, limit, out=out, seen=seen)

    def neighbours(
        self, position: Vec3, radius_cells: int, limit: int, out: list[str], seen: set[str]
    ) -> None:
        """Append the ``limit`` anchors nearest to ``position`` within ``radius_cells`` cells.

        Skipped where the space is dense (:meth:`dense`).
        """
        if self.dense(np.array([position], dtype=np.float64), limit)[0]:
            return
        radius = self.cell * max(radius_cells, 1)
        self._nearest(Kind.ALL, 0, position, limit, out=out, seen=seen, radius=radius, far=False)

    def classes(self, anchor: Anchor) -> Mapping[str, float]:
        """The class distribution of ``anchor``."""
        return anchor_classes(anchor)


_GRID2: Final = np.indices((2, 2, 2)).reshape(3, -1).T
_BIG: Final = range(1 << 40)  # stands for the members of an unlisted (big) key: only len()


def _group(keys: Ints, slots: Slots) -> dict[int, Slots]:
    """``{key: slots with that key}`` (views of one sorted array)."""
    if not len(keys):
        return {}
    order = np.argsort(keys, kind="stable")
    k = keys[order]
    s = slots[order]
    cut = np.flatnonzero(k[1:] != k[:-1]) + 1
    return dict(zip(k[np.r_[0, cut]].tolist(), np.split(s, cut), strict=True))

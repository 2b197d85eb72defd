"""Cells of the working set: the anchors grouped by their whole symbolic description.

A cell holds the anchors that agree on every indexed field (class, synset, colour, size,
location, room, state and the hypernym path), in find order. A grocery space of 100k
anchors has about 1,300 cells, one of 1M about 1,500: far fewer than anchors, and their
number hardly grows with the anchors. Every conjunctive query over the indexed fields
matches a union of whole cells, so

* ``total`` of a query is the sum of the sizes of its cells,
* ``counts_by`` a field groups its cells by their value of that field,
* its first page is a merge of its cells' ordered members,

each costing what the cells number, never what the matches number.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from collections.abc import Iterable, Iterator, Sequence
from typing import Final

from anchoring.model import Anchor
from anchoring.store.query import Field
from anchoring.store.sorted_keys import SortedKeys

CellKey = tuple[str, str, str, str, str, str, str, tuple[str, ...]]
"""category, synset, colour, size, location, room, state, hypernyms (unique, in order)."""

AnchorKey = tuple[float, str, "Cell", Anchor]
"""An anchor's place in find order, ``(-last_seen, symbol, cell, anchor)``: most recently
seen first, ties broken by symbol (unique, so the rest is never compared). The cell and the
anchor ride along: a walk over a posting tests a key against a query's cells, and a page
gives its anchors, without a look-up by symbol (in a large working set each look-up is a
few cache misses, and they were the larger part of a find)."""


_POSITION: Final = {
    Field.CATEGORY: 0,
    Field.SYNSET: 1,
    Field.COLOR: 2,
    Field.SIZE: 3,
    Field.LOCATION: 4,
    Field.ROOM: 5,
    Field.STATE: 6,
}


def cell_key(anchor: Anchor) -> CellKey:
    """The cell of ``anchor``."""
    return (
        anchor.category,
        anchor.synset,
        anchor.color,
        anchor.size,
        anchor.location,
        anchor.room,
        anchor.state.value,
        tuple(dict.fromkeys(anchor.hypernyms)),
    )


def key_entries(key: CellKey) -> Iterator[tuple[Field, str]]:
    """The (field, value) postings an anchor of cell ``key`` belongs to, each once."""
    for field_, position in _POSITION.items():
        yield field_, key[position]  # type: ignore[misc]
    for hypernym in key[7]:
        yield Field.HYPERNYM, hypernym


class Cell:
    """The anchors of one description, in find order; compared by identity.

    ``size`` is ``len(members)``, kept as a plain attribute: sums over hundreds of cells
    read it on every find.
    """

    __slots__ = ("key", "members", "size")

    def __init__(self, key: CellKey) -> None:
        self.key = key
        self.members: SortedKeys[AnchorKey] = SortedKeys()
        self.size = 0

    def add(self, key: AnchorKey) -> None:
        self.members.add(key)
        self.size += 1

    def remove(self, key: AnchorKey) -> None:
        """Raises: KeyError: ``key`` is not a member."""
        self.members.remove(key)
        self.size -= 1

    def reset(self, members: SortedKeys[AnchorKey]) -> None:
        self.members = members
        self.size = len(members)

    def values(self, field_: Field) -> tuple[str, ...]:
        """The cell's values of ``field_`` (one, or the hypernyms)."""
        if field_ is Field.HYPERNYM:
            return self.key[7]
        return (self.key[_POSITION[field_]],)  # type: ignore[return-value]

    def __repr__(self) -> str:
        return f"Cell({self.key!r}, {len(self.members)} anchors)"


class CellTable:
    """The non-empty cells, and for each (field, value) the cells that have it."""

    def __init__(self) -> None:
        self._cells: dict[CellKey, Cell] = {}
        self._by_value: dict[tuple[Field, str], set[Cell]] = defaultdict(set)

    def __len__(self) -> int:
        return len(self._cells)

    def __iter__(self) -> Iterator[Cell]:
        return iter(self._cells.values())

    def cell(self, key: CellKey) -> Cell:
        """The cell of ``key``, made (empty) if it has no anchors yet."""
        cell = self._cells.get(key)
        if cell is None:
            cell = self._cells[key] = Cell(key)
            for entry in key_entries(key):
                self._by_value[entry].add(cell)
        return cell

    def discard_if_empty(self, cell: Cell) -> None:
        """Forget ``cell`` once its last anchor left."""
        if cell.size or self._cells.get(cell.key) is not cell:
            return
        del self._cells[cell.key]
        for entry in key_entries(cell.key):
            cells = self._by_value.get(entry)
            if cells is not None:
                cells.discard(cell)
                if not cells:
                    del self._by_value[entry]

    def matching(self, constraints: Sequence[tuple[Field, str]]) -> set[Cell]:
        """The cells whose anchors satisfy every constraint (at least one is given);
        the caller must not change the set."""
        sets = []
        for entry in constraints:
            cells = self._by_value.get(entry)
            if not cells:
                return set()
            sets.append(cells)
        sets.sort(key=len)
        return sets[0].intersection(*sets[1:]) if len(sets) > 1 else sets[0]


def total(cells: Iterable[Cell]) -> int:
    """How many anchors ``cells`` hold."""
    return sum(cell.size for cell in cells)


def counts(cells: Iterable[Cell], field_: Field) -> Counter[str]:
    """How many anchors of ``cells`` have each value of ``field_`` (an anchor counts once
    per hypernym)."""
    out: Counter[str] = Counter()
    if field_ is Field.HYPERNYM:
        for cell in cells:
            for value in cell.key[7]:
                out[value] += cell.size
        return out
    position = _POSITION[field_]
    for cell in cells:
        out[cell.key[position]] += cell.size  # type: ignore[index]
    return out

"""What a find asks of the working set: the indexed fields and the conjunctive query."""

from __future__ import annotations

from enum import StrEnum
from typing import NamedTuple


class Field(StrEnum):
    """Anchor fields with a posting list."""

    CATEGORY = "category"
    SYNSET = "synset"
    COLOR = "color"
    SIZE = "size"
    LOCATION = "location"
    ROOM = "room"
    STATE = "state"
    HYPERNYM = "hypernym"


class AnchorQuery(NamedTuple):
    """A conjunctive query over the working set; ``None`` fields are unconstrained.

    ``hypernym`` matches anchors whose category has that synset on a hypernym path
    (filled by the semantic layer). Results are ordered most recently seen first, then
    by symbol, and paged by ``offset`` / ``limit``.

    A named tuple rather than a frozen dataclass: a find makes one per call, and a frozen
    dataclass of ten fields costs several times more to build than the search it asks for.
    """

    category: str | None = None
    synset: str | None = None
    color: str | None = None
    size: str | None = None
    location: str | None = None
    room: str | None = None
    state: str | None = None
    hypernym: str | None = None
    limit: int | None = None
    offset: int = 0

    def constraints(self) -> tuple[tuple[Field, str], ...]:
        """The (field, value) pairs the query constrains, in :class:`Field` order."""
        # Spelled out: a loop over the fields with getattr costs three times as much.
        c: list[tuple[Field, str]] = []
        if self.category is not None:
            c.append((Field.CATEGORY, self.category))
        if self.synset is not None:
            c.append((Field.SYNSET, self.synset))
        if self.color is not None:
            c.append((Field.COLOR, self.color))
        if self.size is not None:
            c.append((Field.SIZE, self.size))
        if self.location is not None:
            c.append((Field.LOCATION, self.location))
        if self.room is not None:
            c.append((Field.ROOM, self.room))
        if self.state is not None:
            c.append((Field.STATE, self.state))
        if self.hypernym is not None:
            c.append((Field.HYPERNYM, self.hypernym))
        return tuple(c)

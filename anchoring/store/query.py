"""What a find asks of the working set: the indexed fields and the conjunctive query."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Final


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


@dataclass(frozen=True, slots=True)
class AnchorQuery:
    """A conjunctive query over the working set; ``None`` fields are unconstrained.

    ``hypernym`` matches anchors whose category has that synset on a hypernym path
    (filled by the semantic layer). Results are ordered most recently seen first, then
    by symbol, and paged by ``offset`` / ``limit``.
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

    def constraints(self) -> list[tuple[Field, str]]:
        return [(f, v) for f, name in _FIELDS if (v := getattr(self, name)) is not None]


_FIELDS: Final = tuple((f, f.value) for f in Field)

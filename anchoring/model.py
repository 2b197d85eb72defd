"""The anchor model: symbols, symbolic descriptions, attributes and their history.

An anchor ``αx`` (Persson 2019, §4.1) links a unique symbol ``x`` (``mug-2``) to the sensor
data of one physical object. Its *static* attributes identify it (class with WordNet synset
and probability, colour histogram, binary-descriptor summary); its *volatile* attributes are
indexed by time (position, extent, observed/tracked state, location) and kept as a bounded
history. The symbolic description ``{class, color, size}`` is what the symbolic pre-filter
and the dialogue layer talk about.

Array attributes have fixed shapes so that every producer (perception, simulation, REST) and
every consumer (matching, store) agree:

* ``color_histogram``: float32 ``COLOR_HIST_BINS`` = (hue 16, saturation 4, value 4) over
  OpenCV's HSV ranges (H in [0, 180), S and V in [0, 256)), summing to 1.
* ``fsum``: float32 ``FSUM_SHAPE`` = (32, 8), the f-sum of binary descriptors (§4.4.1): for
  each of the 32 bytes x 8 bits of an ORB descriptor, the fraction of key-points with that
  bit set.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

from anchoring.anchor_state import MatchState, TrackingBelief
from anchoring.errors import InvalidAnchorError

COLOR_HIST_BINS: Final = (16, 4, 4)
FSUM_SHAPE: Final = (32, 8)

Vec3 = tuple[float, float, float]
FloatArray = NDArray[np.float32]


class ColorName(StrEnum):
    """The 13 elemental colour predicates of §4.3.1."""

    WHITE = "white"
    GRAY = "gray"
    BLACK = "black"
    MAGENTA = "magenta"
    PINK = "pink"
    RED = "red"
    BROWN = "brown"
    ORANGE = "orange"
    YELLOW = "yellow"
    GREEN = "green"
    CYAN = "cyan"
    BLUE = "blue"
    VIOLET = "violet"


class SizeName(StrEnum):
    """Size predicates, from the z-score of the bounding-box volume (§4.3.1)."""

    TINY = "tiny"
    SMALL = "small"
    MEDIUM = "medium"
    LARGE = "large"
    HUGE = "huge"


class AnchorState(StrEnum):
    """How the anchor's current volatile attributes were obtained."""

    OBSERVED = "observed"  # perceived in the latest frame that covered it
    TRACKED = "tracked"  # not perceived; position estimated by the tracker
    LOST = "lost"  # not perceived and the belief has decayed: position unknown


class ChangeKind(StrEnum):
    """What happened to an anchor, as carried by the ``/anchoring/anchors`` topic."""

    CREATED = "created"
    UPDATED = "updated"
    DELETED = "deleted"
    MERGED = "merged"


_SYMBOL_RE: Final = re.compile(r"^[a-z0-9_]+(?:[a-z0-9_.]*[a-z0-9_])?-[0-9]+$")
_CATEGORY_RE: Final = re.compile(r"^[a-z0-9_]+(?:[a-z0-9_.]*[a-z0-9_])?$")


def is_symbol(text: str) -> bool:
    """Return whether ``text`` has the form of an anchor symbol (``category-N``)."""
    return bool(_SYMBOL_RE.match(text))


def normalize_category(name: str) -> str:
    """Return the class symbol for a category name: lower case, spaces as underscores.

    Raises:
        InvalidAnchorError: the name is empty or has characters a symbol cannot carry.
    """
    category = name.strip().lower().replace(" ", "_").replace("-", "_")
    if not _CATEGORY_RE.match(category):
        raise InvalidAnchorError(f"invalid category name {name!r}")
    return category


def make_symbol(category: str, number: int) -> str:
    """Return the anchor symbol ``category-number`` (``cup-4``)."""
    return f"{normalize_category(category)}-{number}"


def symbol_number(symbol: str) -> tuple[str, int]:
    """Split an anchor symbol into its category and number.

    Raises:
        InvalidAnchorError: ``symbol`` is not of the form ``category-N``.
    """
    if not is_symbol(symbol):
        raise InvalidAnchorError(f"invalid anchor symbol {symbol!r}")
    category, _, number = symbol.rpartition("-")
    return category, int(number)


@dataclass(frozen=True, slots=True)
class Description:
    """The symbolic description ``{class, color, size}`` of an anchor."""

    category: str
    color: str
    size: str


@dataclass(frozen=True, slots=True)
class Observation:
    """One time-indexed entry of an anchor's volatile attributes."""

    t: float  # seconds since the epoch
    position: Vec3  # metres, in the map frame
    state: AnchorState = AnchorState.OBSERVED
    extent: Vec3 | None = None  # bounding-box side lengths, metres
    location: str = ""


@dataclass(frozen=True, slots=True, eq=False)
class Anchor:
    """An anchor: a persistent symbol with its static and volatile attributes.

    Instances are immutable; the store replaces an anchor by a new instance on every
    update, so readers of the working set never see a half-updated anchor.

    ``matching`` and ``tracking`` are anchoring's own state (:mod:`anchoring.anchor_state`:
    accumulated static attributes, the tracker's belief); ``extra`` is free-form data that
    users attach (``POST /anchors``), never read by anchoring.
    """

    symbol: str
    category: str
    synset: str
    color: str
    size: str
    created: float
    last_seen: float
    position: Vec3
    extent: Vec3 = (0.0, 0.0, 0.0)
    location: str = ""
    room: str = ""
    state: AnchorState = AnchorState.OBSERVED
    class_probability: float = 1.0
    color_histogram: FloatArray | None = field(default=None, repr=False)
    fsum: FloatArray | None = field(default=None, repr=False)
    merged: tuple[str, ...] = ()
    hypernyms: tuple[str, ...] = ()
    history: tuple[Observation, ...] = field(default=(), repr=False)
    matching: MatchState | None = field(default=None, repr=False)
    tracking: TrackingBelief | None = field(default=None, repr=False)
    extra: Mapping[str, Any] = field(default_factory=dict, repr=False)
    # The revision of this state in the anchor space: 0 before it is first committed; a
    # commit of a changed copy expects it unchanged (optimistic concurrency, DESIGN.md).
    rev: int = 0

    def __post_init__(self) -> None:
        if not is_symbol(self.symbol):
            raise InvalidAnchorError(f"invalid anchor symbol {self.symbol!r}")
        if len(self.position) != 3 or len(self.extent) != 3:
            raise InvalidAnchorError("position and extent must have 3 components")
        _check_array("color_histogram", self.color_histogram, COLOR_HIST_BINS)
        _check_array("fsum", self.fsum, FSUM_SHAPE)
        if not 0.0 <= self.class_probability <= 1.0:
            raise InvalidAnchorError(
                f"class_probability must be in [0, 1], got {self.class_probability}"
            )

    @property
    def description(self) -> Description:
        return Description(self.category, self.color, self.size)

    @property
    def volume(self) -> float:
        """Bounding-box volume in cubic metres."""
        return float(self.extent[0] * self.extent[1] * self.extent[2])

    def replace(self, **changes: Any) -> Anchor:
        """Return a copy with ``changes`` applied (validated like a new anchor)."""
        return dataclasses.replace(self, **changes)

    def observe(self, observation: Observation, *, history_limit: int, **changes: Any) -> Anchor:
        """Return the anchor with ``observation`` as its current volatile state, and the
        other ``changes`` (in the same validated copy).

        The history keeps the newest ``history_limit`` entries (trimmed here, in code:
        FerretDB ignores ``$slice`` in ``$push``).
        """
        history = (*self.history, observation)[-history_limit:] if history_limit > 0 else ()
        last_seen = (
            max(self.last_seen, observation.t)
            if observation.state is AnchorState.OBSERVED
            else self.last_seen
        )
        return dataclasses.replace(
            self,
            position=observation.position,
            extent=observation.extent if observation.extent is not None else self.extent,
            location=observation.location or self.location,
            state=observation.state,
            last_seen=last_seen,
            history=history,
            **changes,
        )


def _check_array(name: str, value: FloatArray | None, shape: tuple[int, ...]) -> None:
    if value is None:
        return
    if not isinstance(value, np.ndarray) or value.shape != shape:
        got = getattr(value, "shape", type(value).__name__)
        raise InvalidAnchorError(f"{name} must be an array of shape {shape}, got {got}")
    if value.dtype != np.float32:
        raise InvalidAnchorError(f"{name} must be float32, got {value.dtype}")

"""The matching and tracking state of an anchor: typed fields of :class:`~anchoring.model.Anchor`.

Two small records that anchoring keeps per anchor beyond its symbolic and volatile
attributes, stored as the sub-documents ``matching`` and ``tracking`` of the anchor's
MongoDB document (:mod:`anchoring.store.codec`):

* :class:`MatchState`: the static attributes accumulated over re-acquisitions (running
  class means, colour and size votes), written by anchor management
  (:mod:`anchoring.management.state`) and read by frame matching;
* :class:`TrackingBelief`: what the tracker (:mod:`anchoring.tracking`) believes about an
  anchor it does not perceive (weighted relational hypotheses), or why it lost it; read by
  ``/anchoring/where`` and the anchor summaries, and by a tracker after a restart.

This module sits at the level of :mod:`anchoring.model` (it imports neither management nor
tracking) so that the anchor can carry these records as typed fields.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING, Final

if TYPE_CHECKING:
    from anchoring.model import Anchor, Vec3

UNKNOWN_CATEGORY: Final = "object"


@dataclass(frozen=True, slots=True)
class MatchState:
    """Accumulated static attributes of one anchor.

    Attributes:
        n: observations in the running means (at most the manager's ``memory``).
        classes: class symbol → mean probability over the observations (in the order they
            were accumulated: the first of equal classes leads).
        synsets: class symbol → WordNet synset.
        colors, sizes: predicate → decayed vote weight.
    """

    n: int
    classes: Mapping[str, float]
    synsets: Mapping[str, str]
    colors: Mapping[str, float]
    sizes: Mapping[str, float]

    @classmethod
    def of(cls, anchor: Anchor) -> MatchState:
        """``anchor.matching``, or a state made from its model fields (anchors created over
        REST or imported, and documents whose state could not be read)."""
        if anchor.matching is not None:
            return anchor.matching
        return cls(
            n=1,
            classes={anchor.category: max(anchor.class_probability, 1e-3)},
            synsets={anchor.category: anchor.synset},
            colors={anchor.color: 1.0} if anchor.color else {},
            sizes={anchor.size: 1.0} if anchor.size else {},
        )

    @property
    def top_class(self) -> tuple[str, float]:
        """The leading class and its mean probability (``("object", 0.0)`` without any)."""
        if not self.classes:
            return UNKNOWN_CATEGORY, 0.0
        c = max(self.classes, key=self.classes.__getitem__)
        return c, self.classes[c]


class Relation(StrEnum):
    """Why an anchor is not perceived, as the dialogue layer names it."""

    AT = "at"  # free: where it was (or is heading), nothing known hides it
    BEHIND = "behind"  # free: an observed object stands where it would hide it
    UNDER = "under"  # contact: an observed object covers it from above and carries it along
    IN = "in"  # contact: inside an observed object (whose centre is not above it)


class LostReason(StrEnum):
    """Why the tracker ended a belief (the anchor became ``lost``)."""

    GONE = "gone"  # looked for where it should be and not there
    UNCERTAIN = "uncertain"  # the position spread beyond use (a carrier left the view)
    FORGOTTEN = "forgotten"  # unseen for so long that the belief decayed
    REPLACED = "replaced"  # a new look-alike anchor appeared where it was believed to be


@dataclass(frozen=True, slots=True)
class TrackingHypothesis:
    """One weighted explanation of where an unperceived anchor is.

    Attributes:
        relation: see :class:`Relation`.
        of: the anchor it is ``under``/``in``/``behind`` ("" for ``at``, or none).
        p: its weight; the weights of a belief sum to 1.
        sigma: spread of the position (m, isotropic).
        carried: a contact hypothesis whose reference has moved since it began.
        position: the estimated position (m, map frame).
    """

    relation: Relation
    of: str
    p: float
    sigma: float
    carried: bool
    position: Vec3


@dataclass(frozen=True, slots=True)
class TrackingBelief:
    """The tracker's stored belief about an anchor it does not perceive.

    Attributes:
        since: time of the first frame the anchor was not perceived.
        updated: time of the last update.
        confidence: probability that the object is where one of the hypotheses puts it.
        hypotheses: best first; none once lost.
        lost: when the belief ended (the anchor became lost); ``None`` while it lasts.
        reason: of a lost belief: why it ended.
        successor: of a ``replaced`` one: the new anchor where it was believed to be.
    """

    since: float
    updated: float
    confidence: float
    hypotheses: tuple[TrackingHypothesis, ...] = ()
    lost: float | None = None
    reason: LostReason | None = None
    successor: str = ""

    @property
    def is_lost(self) -> bool:
        return self.lost is not None

"""Beliefs about unobserved anchors: weighted relational hypotheses and their stored form.

A :class:`Belief` is a mixture of :class:`Hypothesis` es (Persson 2019 §7.3 asks for
multi-modal beliefs). Each hypothesis is one *relational* explanation of why the object is
not perceived, with a Gaussian (isotropic, ``sigma`` metres) over its position:

* **contact** (``under`` / ``in`` another anchor, the *reference*): the object moves with
  the reference horizontally (a ball under a cup that slides, an apple cupped by a hand);
  its position is the reference's plus a fixed offset, its height its own (a lifted cup
  does not lift the ball);
* **free** (``at`` its last place, or ``behind`` whatever currently hides it): the object
  keeps its own motion: the velocity it was last seen with, fading (objects stop), and a
  spread that grows with that speed (a hand that left the view could be anywhere soon).

The stored form is the anchor's typed field ``tracking``
(:class:`~anchoring.anchor_state.TrackingBelief`, see :func:`stored_belief`): the
hypotheses best first, each with its relation, reference, weight, spread and position;
once the anchor is lost, no hypotheses and why (:class:`LostReason`; with the new
look-alike anchor that took its place as ``successor``). The store keeps it as the
``tracking`` sub-document (:mod:`anchoring.store.codec`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Final

from anchoring.anchor_state import LostReason, Relation, TrackingBelief, TrackingHypothesis
from anchoring.model import Anchor, AnchorState, Vec3

__all__ = [
    "CONTACT",
    "SUMMARY_HYPOTHESES",
    "Belief",
    "Hypothesis",
    "LostReason",
    "Relation",
    "TrackingBelief",
    "TrackingHypothesis",
    "lost_belief",
    "stored_belief",
    "tracking_summary",
]

CONTACT: Final = frozenset({Relation.UNDER, Relation.IN})
_DIGITS: Final = 4  # stored weights, spreads and positions: 0.1 mm is plenty


@dataclass(slots=True)
class Hypothesis:
    """One relational explanation of an unobserved anchor (mutable tracker state).

    Attributes:
        relation: see :class:`Relation`; for free hypotheses it is set each frame.
        ref: contact: the anchor it moves with; free: the anchor hiding it now ("" none).
        weight: normalised within the belief.
        base: contact: (dx, dy) offset to the reference and the absolute z; free: the
            position at ``t0``.
        velocity: free: the horizontal velocity at ``t0`` (m/s), fading.
        speed_sigma: free: how uncertain that velocity is (m/s; high for an anchor seen
            too briefly to know how it moves).
        t0: when this hypothesis started (s).
        sigma0: its spread at ``t0`` (m).
        ref_start: contact: the reference's horizontal position at ``t0``.
        mean, sigma: the prediction for the current frame.
        carried: contact: the reference has moved since ``t0``.
        contact: whether the relation is a contact one (kept with the relation).
    """

    relation: Relation
    ref: str
    weight: float
    base: Vec3
    t0: float
    sigma0: float
    velocity: tuple[float, float] = (0.0, 0.0)
    speed_sigma: float = 0.0
    ref_start: tuple[float, float] = (0.0, 0.0)
    mean: Vec3 = (0.0, 0.0, 0.0)
    sigma: float = 0.0
    carried: bool = False
    contact: bool = field(init=False, default=False)

    def __post_init__(self) -> None:
        self.contact = self.relation in CONTACT

    def become_free(self) -> None:
        """Turn into a free hypothesis (its container is gone)."""
        self.relation, self.ref, self.contact = Relation.AT, "", False


@dataclass(slots=True)
class Belief:
    """What the tracker believes about one unobserved anchor.

    Attributes:
        symbol, category, color: the anchor (look-alike tests use colour and extent).
        extent: its bounding-box sides (m).
        since: time of the first frame it was not perceived.
        updated: time of the last update.
        confidence: probability that the object is still where one of the hypotheses puts
            it (decays with negative evidence and with time); weights sum to 1 besides.
        hypotheses: best first after each update.
        origin: where it was last perceived (its position once lost).
        neighbours: anchors perceived with it in its last frame, near it: (symbol, weight,
            x, y), weights summing to 1. While they are perceived, its place is in view; one
            that has not moved since cannot have come to hide it.
        movers: neighbours seen away from where they were, or that carry or cover it (a
            hand that took it): their vanishing says nothing about the view.
    """

    symbol: str
    category: str
    color: str
    extent: Vec3
    since: float
    updated: float
    confidence: float = 1.0
    hypotheses: list[Hypothesis] = field(default_factory=list)
    origin: Vec3 = (0.0, 0.0, 0.0)
    neighbours: tuple[tuple[str, float, float, float], ...] = ()
    movers: set[str] = field(default_factory=set)
    predicted_at: float = -math.inf
    emitted: tuple[Any, ...] | None = None

    @property
    def top(self) -> Hypothesis:
        """The most probable hypothesis (a belief always has one; the tracker keeps them
        sorted, best first, after every update)."""
        return self.hypotheses[0]


def _rounded(v: Vec3) -> Vec3:
    return (round(v[0], _DIGITS), round(v[1], _DIGITS), round(v[2], _DIGITS))


def stored_belief(belief: Belief) -> TrackingBelief:
    """The stored form of a belief (module docs), hypotheses best first."""
    hyps = sorted(belief.hypotheses, key=lambda h: -h.weight)
    return TrackingBelief(
        since=belief.since,
        updated=belief.updated,
        confidence=round(belief.confidence, _DIGITS),
        hypotheses=tuple(
            TrackingHypothesis(
                relation=h.relation,
                of=h.ref,
                p=round(h.weight, _DIGITS),
                sigma=round(h.sigma, _DIGITS),
                carried=h.carried,
                position=_rounded(h.mean),
            )
            for h in hyps
        ),
    )


def lost_belief(
    belief: Belief, t: float, reason: LostReason, successor: str = ""
) -> TrackingBelief:
    """The stored form of a belief that ended at ``t``: the anchor is lost (``successor``:
    the new anchor that appeared where it was believed to be, a candidate for a merge)."""
    return TrackingBelief(
        since=belief.since,
        updated=t,
        confidence=round(belief.confidence, _DIGITS),
        lost=t,
        reason=reason,
        successor=successor,
    )


SUMMARY_HYPOTHESES: Final = 3


def tracking_summary(anchor: Anchor) -> dict[str, Any] | None:
    """The tracked state of an anchor for ``/anchoring/anchors`` messages; ``None`` while it
    is observed (or has no belief)::

        {"confidence": 0.97, "since": 1700000002.4, "reason": "",
         "hypotheses": [{"relation": "under", "of": "cup-2", "p": 0.71}, ...]}  (best 3)
    """
    stored = anchor.tracking
    if anchor.state is AnchorState.OBSERVED or stored is None:
        return None
    return {
        "confidence": stored.confidence,
        "since": stored.since,
        "reason": stored.reason.value if stored.reason is not None else "",
        "hypotheses": [
            {"relation": h.relation.value, "of": h.of, "p": h.p}
            for h in stored.hypotheses[:SUMMARY_HYPOTHESES]
        ],
    }

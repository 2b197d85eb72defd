"""The *track* hook: how anchors that are not perceived get their state and position.

Anchor management is coupled loosely with tracking (§5.2.2): after each frame's matching,
the manager hands the tracker the anchors it re-acquired or acquired (with their new
states) and the *active* anchors it did not perceive, and writes back what the tracker
estimates for the latter — in the same batched store write as the frame's matches. Since
matching compares a percept with the anchor's last position (Eq 5.1), a tracked position
is what re-acquisition then uses.

An anchor is *active* while it was observed within ``active_window_s`` of the frame or is
being tracked; a tracker that declares an anchor :attr:`~anchoring.model.AnchorState.LOST`
ends its activity. Without a tracker (:class:`NullTracker`) unperceived anchors keep their
last state: nothing is written for them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from anchoring.anchor_state import TrackingBelief
from anchoring.model import Anchor, AnchorState, Vec3


@dataclass(frozen=True, slots=True, eq=False)
class TrackFrame:
    """What the tracker sees of one frame.

    Attributes:
        t: the frame's time, seconds since the epoch.
        observed: symbol → the anchor's new state, for every anchor re-acquired or acquired
            in this frame (positions of possible occluders, containers and carriers).
        unobserved: active anchors not perceived in this frame, in their current state.
        acquired: the symbols of ``observed`` that are new in this frame.
    """

    t: float
    observed: Mapping[str, Anchor]
    unobserved: Sequence[Anchor]
    acquired: frozenset[str] = frozenset()


@dataclass(frozen=True, slots=True)
class TrackEstimate:
    """The tracker's estimate for one unperceived anchor.

    Attributes:
        symbol: the anchor.
        state: :attr:`AnchorState.TRACKED` (position estimated) or :attr:`AnchorState.LOST`.
        position: the estimated position; ``None`` keeps the last one.
        belief: becomes ``anchor.tracking`` (weighted hypotheses, or why it was lost),
            replacing the old one; ``None`` clears it.
    """

    symbol: str
    state: AnchorState = AnchorState.TRACKED
    position: Vec3 | None = None
    belief: TrackingBelief | None = None


class Tracker(Protocol):
    """Estimates unperceived anchors each frame; called once per frame, in frame order."""

    def track(self, frame: TrackFrame) -> Sequence[TrackEstimate]:
        """Return estimates for (a subset of) ``frame.unobserved``; others stay unchanged.

        Must not block: it runs inside the frame's processing (budget a few milliseconds).
        """
        ...


class NullTracker:
    """No tracking: unperceived anchors keep their last state and position."""

    def track(self, frame: TrackFrame) -> Sequence[TrackEstimate]:
        return ()

"""Probabilistic tracking of unobserved anchors: occlusion, containment, carrying (issue 7).

:class:`AnchorTracker` plugs into anchor management's *track* hook
(``AnchorManager(space, tracker=AnchorTracker())``) and keeps, for every active anchor that
is not perceived, a multi-modal belief of weighted relational hypotheses ("under cup-2 with
0.7, under cup-1 with 0.3"), stored as the anchor's typed field ``tracking``
(:class:`TrackingBelief`).
"""

from anchoring.anchor_state import LostReason, Relation, TrackingBelief, TrackingHypothesis
from anchoring.tracking.belief import Belief, Hypothesis, lost_belief, stored_belief
from anchoring.tracking.evidence import CoverConfig, ObservedSet, View
from anchoring.tracking.tracker import AnchorTracker, TrackerConfig, TrackerStats
from anchoring.tracking.view import CameraView

__all__ = [
    "AnchorTracker",
    "Belief",
    "CameraView",
    "CoverConfig",
    "Hypothesis",
    "LostReason",
    "ObservedSet",
    "Relation",
    "TrackerConfig",
    "TrackerStats",
    "TrackingBelief",
    "TrackingHypothesis",
    "View",
    "lost_belief",
    "stored_belief",
]

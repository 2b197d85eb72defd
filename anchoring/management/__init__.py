"""Anchor management: acquire / re-acquire / track / merge over the anchor working set.

``AnchorManager(store).process(percepts, t)`` anchors one frame: candidates from a symbolic
pre-filter (relaxed step by step), similarity vectors, the learned match model, a global
assignment, then one batched store write. Trackers plug in through :class:`Tracker`.
"""

from anchoring.management.index import MatchIndex
from anchoring.management.manager import (
    Action,
    AnchorManager,
    FrameReport,
    ManagerConfig,
    PerceptOutcome,
)
from anchoring.management.matcher import Assignment, FrameMatcher, Level, MatchConfig
from anchoring.management.space import AnchorSpace, MemorySpace
from anchoring.management.state import MatchState, acquire, reacquire
from anchoring.management.tracking import NullTracker, Tracker, TrackEstimate, TrackFrame

__all__ = [
    "Action",
    "AnchorManager",
    "AnchorSpace",
    "Assignment",
    "FrameMatcher",
    "FrameReport",
    "Level",
    "ManagerConfig",
    "MatchConfig",
    "MatchIndex",
    "MatchState",
    "MemorySpace",
    "NullTracker",
    "PerceptOutcome",
    "TrackEstimate",
    "TrackFrame",
    "Tracker",
    "acquire",
    "reacquire",
]

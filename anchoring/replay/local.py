"""Anchoring a recording in this process, as the server anchors it (``anchor-replay --local``).

Each run of a recording is its own episode: a fresh anchor space and manager per run, with
the shipped match model (or another model file) and, unless turned off, the tracker.
"""

from __future__ import annotations

import time
from pathlib import Path

from anchoring.management import AnchorManager, MemorySpace
from anchoring.matching.model import load_default_model, load_model
from anchoring.replay.recording import RecordedFrame
from anchoring.tracking import AnchorTracker


class LocalAnchoring:
    """The anchor managers of a recording's runs.

    Args:
        tracker: track unperceived anchors, as the server does.
        model_path: this match model file instead of the shipped one.

    Raises:
        MatchModelError: the model cannot be loaded.
    """

    def __init__(self, *, tracker: bool = True, model_path: Path | None = None) -> None:
        self.tracker = tracker
        self.model = load_model(model_path) if model_path is not None else load_default_model()
        self._managers: dict[str, AnchorManager] = {}

    def manager(self, run: str) -> AnchorManager:
        """The manager of ``run`` (made, on a fresh anchor space, at its first frame)."""
        manager = self._managers.get(run)
        if manager is None:
            tracker = AnchorTracker() if self.tracker else None
            manager = self._managers[run] = AnchorManager(
                MemorySpace(), self.model, tracker=tracker
            )
        return manager

    @staticmethod
    def stamp(frame: RecordedFrame) -> float:
        """When the frame was perceived (now, for a frame with no stamp)."""
        return frame.stamp if frame.stamp > 0 else time.time()

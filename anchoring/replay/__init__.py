"""Recordings of percept streams with ground truth, replayed and scored (``anchor-replay``).

Evaluation code: nothing in the server imports it.
"""

from anchoring.replay.recording import (
    RecordedFrame,
    RecordingError,
    frame_line,
    read_recording,
    write_recording,
)
from anchoring.replay.scoring import FamilyScores, Outcome, score, scores_table

__all__ = [
    "FamilyScores",
    "Outcome",
    "RecordedFrame",
    "RecordingError",
    "frame_line",
    "read_recording",
    "score",
    "scores_table",
    "write_recording",
]

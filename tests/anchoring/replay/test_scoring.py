"""Scoring a replay against truth ids: acquisitions, re-acquisitions, switches, per family."""

from __future__ import annotations

import json

import numpy as np
import pytest

from anchoring.model import COLOR_HIST_BINS, FSUM_SHAPE
from anchoring.perception.percept import PerceptAttributes
from anchoring.replay import Outcome, RecordedFrame, frame_line, score
from anchoring.replay.recording import parse_line
from anchoring.replay.scoring import ALL


def _frame(truth: list[int | None], family: str = "f", run: str = "") -> RecordedFrame:
    histogram = np.zeros(COLOR_HIST_BINS, np.float32)
    histogram[0, 0, 0] = 1.0
    percepts = [
        PerceptAttributes(
            (float(i), 0.0, 0.8), (0.1, 0.1, 0.1), histogram, np.zeros(FSUM_SHAPE, np.float32)
        )
        for i in range(len(truth))
    ]
    return parse_line(json.dumps(frame_line(percepts, truth, stamp=1.0, family=family, run=run)), 1)


def _outcomes(*pairs: tuple[str, str]) -> list[Outcome]:
    return [Outcome(i, symbol, action) for i, (symbol, action) in enumerate(pairs)]


A, R = "acquired", "reacquired"


@pytest.mark.parametrize(
    ("frames", "outcomes", "expected"),
    [
        pytest.param(  # two objects, anchored right throughout
            [_frame([1, 2]), _frame([1, 2])],
            [_outcomes(("a-1", A), ("b-1", A)), _outcomes(("a-1", R), ("b-1", R))],
            {
                "acquire": (2, 2),
                "reacquire": (2, 2),
                "switches": 0,
                "idf1": 1.0,
                "confusion": (0, 0, 0),
            },
            id="right",
        ),
        pytest.param(  # object 2 re-acquired object 1's anchor at its first sighting
            [_frame([1]), _frame([2])],
            [_outcomes(("a-1", A)), _outcomes(("a-1", R))],
            {
                "acquire": (2, 1),
                "reacquire": (0, 0),
                "switches": 0,
                "idf1": 0.5,
                "confusion": (1, 0, 0),
            },
            id="replaced at the same spot",
        ),
        pytest.param(  # object 1 seen again, given a new anchor, then that one again
            [_frame([1]), _frame([1]), _frame([1])],
            [_outcomes(("a-1", A)), _outcomes(("a-2", A)), _outcomes(("a-2", R))],
            {
                "acquire": (1, 1),
                "reacquire": (2, 0),
                "switches": 1,
                "idf1": 2 / 3,
                "confusion": (0, 1, 1),
            },
            id="moved while unseen",
        ),
        pytest.param(  # clutter (0) and unknown percepts (None) are not scored
            [_frame([0, None, 1])],
            [_outcomes(("x-1", A), ("y-1", A), ("a-1", A))],
            {
                "acquire": (1, 1),
                "reacquire": (0, 0),
                "switches": 0,
                "idf1": 1.0,
                "confusion": (0, 0, 0),
            },
            id="clutter",
        ),
    ],
)
def test_scores(
    frames: list[RecordedFrame], outcomes: list[list[Outcome]], expected: dict[str, object]
) -> None:
    result = score(frames, outcomes)[ALL]
    assert (result.acquire_n, result.acquire_ok) == expected["acquire"]
    assert (result.reacquire_n, result.reacquire_ok) == expected["reacquire"]
    assert result.id_switches == expected["switches"]
    assert result.idf1 == pytest.approx(expected["idf1"])
    assert (result.merged, result.split, result.other) == expected["confusion"]


def test_families_and_runs_are_scored_apart() -> None:
    frames = [_frame([1], "twins", "0"), _frame([1], "lighting", "1"), _frame([1], "twins", "0")]
    outcomes = [_outcomes(("a-1", A)), _outcomes(("a-1", A)), None]
    scores = score(frames, outcomes)
    assert list(scores) == ["lighting", "twins", ALL]
    # object 1 of run 1 is another object than object 1 of run 0: its own acquisition, and
    # "a-1" of run 1 is a fresh anchor of its own anchor space
    assert (scores["lighting"].acquire_n, scores["lighting"].acquire_ok) == (1, 1)
    assert (scores["twins"].frames, scores["twins"].not_anchored) == (2, 1)
    assert scores[ALL].objects == 2


def test_one_outcome_list_per_frame() -> None:
    with pytest.raises(ValueError, match="1 outcomes for 2 frames"):
        score([_frame([1]), _frame([1])], [None])

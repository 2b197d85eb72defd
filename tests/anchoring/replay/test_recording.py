"""Recordings: JSON Lines of percept messages with truth ids; bad lines are named."""

from __future__ import annotations

import io
import json
from typing import Any

import numpy as np
import pytest

from anchoring.model import COLOR_HIST_BINS, FSUM_SHAPE
from anchoring.perception.percept import PerceptAttributes
from anchoring.replay import RecordingError, frame_line, read_recording, write_recording


def _percept(x: float) -> PerceptAttributes:
    histogram = np.zeros(COLOR_HIST_BINS, np.float32)
    histogram[2, 1, 1] = 1.0
    return PerceptAttributes(
        (x, 0.0, 0.8),
        (0.08, 0.08, 0.1),
        histogram,
        np.full(FSUM_SHAPE, 0.5, np.float32),
        "cup",
        "cup.n.01",
        0.9,
    )


def _line(**changes: Any) -> str:
    doc = frame_line([_percept(0.1), _percept(0.5)], [3, None], stamp=1_700_000_000.25)
    doc.update(changes)
    return json.dumps(doc)


def test_a_recording_round_trips() -> None:
    out = io.StringIO()
    lines = [
        frame_line([_percept(0.1), _percept(0.5)], [3, 0], stamp=10.5, family="twins", run="7"),
        frame_line([_percept(0.2)], [None], stamp=11.0, partition="kitchen"),
    ]
    assert write_recording(lines, out) == 2
    first, second = read_recording(io.StringIO(out.getvalue() + "\n"))
    assert (first.line, first.truth, first.family, first.run, first.stamp) == (
        1, (3, 0), "twins", "7", 10.5
    )  # fmt: skip
    assert "truth" not in first.message["percepts"][0]  # what is sent carries no truth
    assert "family" not in first.message
    assert first.decoded.percepts[1].position == pytest.approx((0.5, 0.0, 0.8))
    assert (second.truth, second.family, second.decoded.partition) == ((None,), "", "kitchen")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{not json", "line 1: not JSON"),
        ("[1, 2]", "line 1: a frame must be a JSON object"),
        (_line(percepts="none"), "line 1: percepts"),
        (_line(family=["a"]), "line 1: family must be a string"),
        (_line(run="x" * 201), "line 1: run must be a string"),
    ],
)
def test_a_bad_line_is_named(text: str, message: str) -> None:
    with pytest.raises(RecordingError, match=message):
        list(read_recording(io.StringIO(text)))


@pytest.mark.parametrize("truth", [-1, "3", 2.5, True])
def test_a_bad_truth_is_named(truth: object) -> None:
    doc = json.loads(_line())
    doc["percepts"][1]["truth"] = truth
    text = "\n" + json.dumps(doc)  # line 2: a blank line is skipped but counted
    with pytest.raises(RecordingError, match=r"line 2: percepts\[1\].truth"):
        list(read_recording(io.StringIO(text)))


def test_a_bad_percept_is_named_with_its_line() -> None:
    doc = json.loads(_line())
    doc["percepts"][0]["color_histogram"] = [5.0] * 256
    with pytest.raises(RecordingError, match=r"line 1: percepts\[0\].color_histogram"):
        list(read_recording(io.StringIO(json.dumps(doc))))

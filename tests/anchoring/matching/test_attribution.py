"""Blaming wrong decisions on the pre-filter or the model (``anchor-eval families --why``)."""

from __future__ import annotations

import asyncio
import json
from pathlib import Path

import pytest

from anchoring.matching.attribution import Blame, ErrorKind, FirstError, replay_attributed
from anchoring.matching.eval_cli import main
from anchoring.perception.percept import PerceptAttributes
from anchoring.replay.cli import replay_local
from anchoring.replay.recording import RecordedFrame, frame_line, parse_line
from tests.anchoring.management.conftest import make_percept

T0 = 1_700_000_000.0
MUG = make_percept()  # a red small coffee mug at (0, 0, 0.8)
Frames = list[tuple[float, list[tuple[PerceptAttributes, int]]]]  # (t, [(percept, truth)])


def _recording(
    frames: Frames,
) -> list[RecordedFrame]:
    lines = []
    for k, (t, seen) in enumerate(frames):
        line = frame_line([p for p, _ in seen], [i for _, i in seen], stamp=T0 + t,
                          family="made", run="r")  # fmt: skip
        lines.append(parse_line(json.dumps(line), k + 1))
    return lines


def _blame(frames: Frames) -> list[FirstError]:
    _, errors = asyncio.run(replay_attributed(_recording(frames)))
    return errors


UNPROPOSABLE = make_percept(
    "banana", (1.5, 0.0, 0.8), color="blue", size="large", top=(("banana", 0.9), ("apple", 0.05))
)


@pytest.mark.parametrize(
    ("frames", "expected"),
    [
        pytest.param(
            [(0.0, [(MUG, 1)]), (0.5, [(MUG, 1)])], [], id="acquired then re-acquired: no error"
        ),
        pytest.param(
            [(0.0, [(MUG, 1)]), (5.0, [(UNPROPOSABLE, 1)])],
            [(ErrorKind.SPLIT, Blame.PREFILTER, False)],
            id="back 1.5 m away with another class, colour and size: never proposed",
        ),
        pytest.param(
            [(0.0, [(MUG, 1)]), (5.0, [(MUG, 2)])],
            [(ErrorKind.MERGED, Blame.MODEL, False)],
            id="another object exactly where the first was: taken for it",
        ),
        pytest.param(
            [(0.0, [(MUG, 1)]), (5.0, [(MUG, 2)]), (5.5, [(MUG, 2)])],
            [(ErrorKind.MERGED, Blame.MODEL, False)],
            id="a merged object following the anchor it took recovers nothing",
        ),
        pytest.param(
            [(0.0, [(MUG, 1)]), (5.0, [(UNPROPOSABLE, 1)]), (5.5, [(UNPROPOSABLE, 1)])],
            [(ErrorKind.SPLIT, Blame.PREFILTER, False)],
            id="only the first wrong decision is blamed",
        ),
        pytest.param(
            [(0.0, [(MUG, 1)]), (5.0, [(UNPROPOSABLE, 1)]), (5.5, [(MUG, 1)])],
            [(ErrorKind.SPLIT, Blame.PREFILTER, True)],
            id="seen as it was again: its anchor is back",
        ),
    ],
)
def test_each_first_error_is_blamed(
    frames: Frames,
    expected: list[tuple[ErrorKind, Blame, bool]],
) -> None:
    assert [(e.kind, e.blame, e.recovered) for e in _blame(frames)] == expected


def test_asking_why_changes_no_decision() -> None:
    frames = _recording(
        [(0.0, [(MUG, 1)]), (5.0, [(UNPROPOSABLE, 1)]), (9.0, [(MUG, 2), (UNPROPOSABLE, 1)])]
    )
    attributed, _ = asyncio.run(replay_attributed(frames))
    assert attributed == asyncio.run(replay_local(frames))


@pytest.mark.slow
def test_families_why_adds_the_causes_to_the_scores(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    common = ["families", "--split", "tune", "--runs", "1", "--families", "moved_far,swapped",
              "--cache", str(tmp_path / "cache"), "--json", "--quiet", "--no-plot"]  # fmt: skip
    assert main([*common, "--out", str(tmp_path / "plain")]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main([*common, "--why", "--out", str(tmp_path / "why")]) == 0
    why = json.loads(capsys.readouterr().out)
    assert why["families"] == plain["families"]  # the probe decides nothing
    errors = why["first_errors"]
    every = why["families"]["all"]
    assert len({(e["run"], e["truth"]) for e in errors}) == len(errors) <= every["objects"]
    for kind in ErrorKind:
        assert sum(e["kind"] == kind for e in errors) <= every["confusion"][kind.value]
    assert {e["blame"] for e in errors} <= {b.value for b in Blame}
    assert (
        "Why (each object's first wrong decision)"
        in (tmp_path / "why/families-tune.md").read_text()
    )

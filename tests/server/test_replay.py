"""``anchor-replay`` against the real server: a recorded scenario, played over the WebSocket,
scores as it does anchored in-process (the same model and tracker, a fresh anchor space)."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from tests.conftest import REPO, RunningServer


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, *args], capture_output=True, text=True, cwd=REPO, timeout=600, check=False
    )


def _scores(*args: str) -> dict[str, Any]:
    done = _run("-m", "anchoring.replay.cli", *args, "--json", "--quiet")
    assert done.returncode == 0, done.stderr
    scores: dict[str, Any] = json.loads(done.stdout)
    return scores


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("replay") / "moved_unseen.jsonl"
    done = _run(
        "-m", "anchoring.tracking.cli", "moved_unseen", "--runs", "1", "--split", "train",
        "--seed", "3", "--record", str(path), "--no-cache", "--quiet",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    return path


def test_a_recording_replayed_into_the_server_scores_as_in_process(
    recording: Path, start_server: Callable[..., RunningServer]
) -> None:
    server = start_server(ANCHOR_SEED_ANCHORS="0")
    over_the_wire = _scores(str(recording), "--url", server.ws)
    in_process = _scores(str(recording), "--local")
    frames = sum(1 for line in recording.read_text().splitlines() if line.strip())
    assert over_the_wire["all"]["frames"] == frames
    assert over_the_wire["all"]["not_anchored"] == 0
    assert over_the_wire["moved_unseen"]["acquire"]["n"] > 0
    assert over_the_wire == in_process


def test_a_bad_recording_is_refused_with_its_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"header": {"stamp": 1.0}, "percepts": []}\n{"percepts": 5}\n')
    done = _run("-m", "anchoring.replay.cli", str(bad), "--local")
    assert done.returncode == 2
    assert "line 2: percepts" in done.stderr


def test_an_unreachable_server_is_an_error_not_a_traceback(recording: Path) -> None:
    done = _run("-m", "anchoring.replay.cli", str(recording), "--url", "ws://127.0.0.1:9/")
    assert done.returncode == 1
    assert "cannot replay into ws://127.0.0.1:9/" in done.stderr
    assert "Traceback" not in done.stderr


BAD_FRAMES_ARGS = [
    ({"after": "yesterday"}, "'after' must be a number"),
    ({"limit": 5000}, "'limit' must be between 1 and 1024"),
    ({"limit": 2.5}, "'limit' must be an integer"),
    ({"partition": 7}, "'partition' must be a string"),
    ({"since": 1.0}, "unknown argument(s) 'since'"),
]


def test_the_frames_service_names_a_bad_argument(
    start_server: Callable[..., RunningServer], ros: Callable[[RunningServer], Any]
) -> None:
    import roslibpy

    client = ros(start_server(ANCHOR_SEED_ANCHORS="0"))
    service = roslibpy.Service(client, "/anchoring/perception/frames", "any")
    assert service.call(roslibpy.ServiceRequest({}), timeout=10) == {"frames": [], "kept": 0}
    for args, message in BAD_FRAMES_ARGS:
        with pytest.raises(roslibpy.core.ServiceException) as refused:
            service.call(roslibpy.ServiceRequest(args), timeout=10)
        assert message in str(refused.value), args

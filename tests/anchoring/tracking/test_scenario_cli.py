"""``anchor-scenario`` over rendered frames, the real pipeline and the real manager."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from anchoring.tracking.cli import main, scenario_names

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One frame cache for the module: each run is rendered and perceived once."""
    return tmp_path_factory.mktemp("scenario-cache")


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, object]:
    assert main([*args, "--json", "--quiet"]) == 0
    doc: dict[str, object] = json.loads(capsys.readouterr().out)
    return doc


def test_only_the_tracker_follows_the_hidden_apple(
    capsys: pytest.CaptureFixture[str], cache: Path, tmp_path: Path
) -> None:
    plot = tmp_path / "apple.png"
    doc = _run(
        capsys, "apple_hand", "--runs", "1", "--split", "train", "--seed", "1", "--compare",
        "--cache", str(cache), "--plot", str(plot),
    )  # fmt: skip
    per_run = doc["per_run"]
    assert isinstance(per_run, dict)
    with_tracker, without = per_run["tracker"][0], per_run["no_tracker"][0]
    assert with_tracker["checks"]["kept"] is True
    assert with_tracker["checks"]["state_before_seen"] == "tracked"
    assert with_tracker["checks"]["error_before_seen_m"] < 0.1
    # Without it the anchor stays where the apple was last seen, tens of cm from the hand
    # (the seed's model then also gave the apple a new anchor, apple-2; the retrained one
    # re-acquires it by appearance: docs/tracking.md).
    assert without["checks"]["state_before_seen"] == "observed"
    assert without["checks"]["error_before_seen_m"] > 0.2
    assert with_tracker["frames"] == without["frames"] > 50
    summary = doc["summary"]
    assert isinstance(summary, dict)
    assert summary["tracker"]["kept_rate"] == 1.0
    assert "id_switches" in summary["no_tracker"]
    assert plot.stat().st_size > 10_000


def test_the_tracker_names_the_cup_that_holds_the_ball(
    capsys: pytest.CaptureFixture[str], cache: Path
) -> None:
    doc = _run(capsys, "shell_game", "--swaps", "3", "--runs", "1", "--split", "train",
               "--seed", "1", "--cache", str(cache))  # fmt: skip
    run = doc["per_run"]["tracker"][0]  # type: ignore[index]
    assert run["checks"]["answer_source"] == "tracker"
    assert run["checks"]["cup_right"] is True
    assert run["checks"]["answer"] == run["checks"]["truth"]
    assert run["checks"]["p_true"] > 0.5
    assert run["scenario"] == "shell_game_3"


def test_scenarios_are_listed(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["list"]) == 0
    listed = capsys.readouterr().out.split()
    assert listed == scenario_names()
    assert {"apple_hand", "shell_game", "leave_view", "taken_away", "twins"} <= set(listed)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["juggling"], "unknown"),
        (["twins", "--swaps", "3"], "shell game only"),
        (["twins", "--seed", "5"], "not all in the test split"),
        (["apple_hand", "--split", "tune", "--seed", "10000"], "not all in the tune split"),
        (["clutter", "--split", "tune"], "only in the test split"),
        (["long_absence", "--split", "train"], "only in the test split"),
    ],
)
def test_bad_requests_exit_with_a_reason(
    capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    assert main([*args, "--runs", "1", "--no-cache", "--quiet"]) == 2
    assert message in capsys.readouterr().err

"""``anchor-eval families``: families of one split anchored and scored, with files and plot."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from anchoring.matching.eval_cli import main

pytestmark = pytest.mark.slow


def test_families_of_the_tune_split_are_scored_per_family(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "eval"
    code = main([
        "families", "--split", "tune", "--runs", "1", "--families", "leave_return,replaced",
        "--cache", str(tmp_path / "cache"), "--out", str(out), "--json", "--quiet",
    ])  # fmt: skip
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["split"] == "tune"
    assert doc["seeds"] == [5000, 5000]
    assert set(doc["families"]) == {"leave_return", "replaced", "all"}
    every = doc["families"]["all"]
    assert every["objects"] == sum(
        doc["families"][f]["objects"] for f in ("leave_return", "replaced")
    )
    assert every["acquire"]["n"] == every["objects"]  # each object is first seen once
    assert every["reacquire"]["n"] > every["objects"]
    assert 0.0 <= every["idf1"] <= 1.0
    assert json.loads((out / "families-tune.json").read_text()) == doc
    table = (out / "families-tune.md").read_text()
    assert table.startswith("tune split: 1 runs per family, seeds 5000-5000")
    assert "| replaced |" in table
    assert (out / "families-tune.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--split", "tune", "--families", "clutter"], "only in the test split"),
        (["--split", "train", "--families", "long_absence"], "only in the test split"),
        (["--seed", "42"], "not all in the test split"),
        (["--split", "tune", "--seed", "9999", "--runs", "2"], "not all in the tune split"),
        (["--families", "juggling"], "unknown scenario"),
    ],
)
def test_bad_requests_exit_with_a_reason(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["families", *args, "--out", str(tmp_path), "--no-cache", "--quiet"]) == 2
    assert message in capsys.readouterr().err

"""``anchor-eval train`` end to end on a small protocol: candidates, choice, model, report."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from anchoring.matching.eval_cli import main
from anchoring.matching.model import load_model

pytestmark = pytest.mark.slow


def test_train_writes_the_chosen_model_with_its_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "model.npz"
    code = main([
        "train", "--classifiers", "nu_svm_hik,mlp", "--families", "leave_return,replaced",
        "--train-runs", "2", "--tune-runs", "1", "--cache", str(tmp_path / "cache"),
        "--out", str(out), "--quiet",
    ])  # fmt: skip
    assert code == 0
    report = json.loads(out.with_suffix(".report.json").read_text())
    labels = [c["classifier"] for c in report["candidates"]]
    assert labels == ["nu_svm_hik", "mlp", "nu_svm_hik+mlp"]  # the mean joins the two
    model = load_model(out)
    assert model.meta["classifier"] == report["chosen"] in labels
    assert model.meta["data"]["split"] == "train"
    assert model.meta["data"]["seeds"] == [0, 1]
    for c in report["candidates"]:
        assert set(c["tune"]["families"]) == {"leave_return", "replaced", "all"}
        assert c["tune"]["split"] == "tune"
        assert set(c["tracking"]) == {"apple_hand", "shell_game_10"}
        assert 0.0 <= c["scale_check"]["new_acquired"] <= 1.0
        assert c["call_us"]["64_pairs"] > 0
    text = out.with_suffix(".report.md").read_text()
    assert text.startswith("Tune split, 1 runs per family")
    assert f"chosen: **{report['chosen']}**" in text
    assert str(out) in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--families", "clutter"], "only in the test split"),
        (["--families", "juggling"], "unknown scenario"),
        (["--classifiers", "forest"], "forest"),
    ],
)
def test_bad_requests_exit_with_a_reason(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    try:
        code = main(["train", *args, "--train-runs", "1", "--tune-runs", "1", "--no-cache",
                     "--out", str(tmp_path / "m.npz"), "--quiet"])  # fmt: skip
    except SystemExit as exc:  # argparse refuses an unknown classifier
        code = int(exc.code or 0)
    assert code == 2
    assert message in capsys.readouterr().err

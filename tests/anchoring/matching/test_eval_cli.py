"""``anchor-eval`` end to end on a small protocol: table, curves, sequences, CSV, plots, JSON."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from anchoring.matching.classifiers import ClassifierName
from anchoring.matching.eval_cli import main

pytestmark = pytest.mark.slow


def test_eval_cli_writes_every_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "eval"
    code = main([
        "--scenarios", "twins", "--train-seeds", "0,1", "--split", "tune",
        "--held-out-seeds", "5000",
        "--labels", "20,40", "--repeats", "2", "--sequence-models", "default,svm_rbf",
        "--cache", str(tmp_path / "cache"), "--out", str(out), "--json",
    ])  # fmt: skip
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    table = {r["classifier"]: r for r in result["pairs_table"]}
    assert set(table) == {c.value for c in ClassifierName if not c.semi_supervised}
    assert all(0.5 <= r["accuracy"] <= 1.0 and r["test_pairs"] > 0 for r in table.values())
    curves = result["learning_curves"]
    assert {(r["classifier"], r["labels"]) for r in curves} == {
        (c.value, n) for c in ClassifierName if c is not ClassifierName.HGB for n in (20, 40)
    }
    assert all(r["repeats"] == 2 and r["accuracy_std"] >= 0 for r in curves)
    sequences = {(r["model"], r["scenario"]): r for r in result["sequences"]}
    assert set(sequences) == {(m, s) for m in ("default", "svm_rbf") for s in ("twins", "all")}
    assert all(r["objects"] > 0 and 0 <= r["idf1"] <= 1 for r in sequences.values())
    assert (result["data"]["split"], result["data"]["held_out_seeds"]) == ("tune", [5000])
    for name in ("pairs_table.csv", "learning_curves.csv", "sequences.csv"):
        with (out / name).open() as fh:
            assert len(list(csv.DictReader(fh))) > 0
    assert (out / "learning_curves.png").stat().st_size > 10_000
    assert (out / "sequences.png").stat().st_size > 10_000


def test_eval_cli_refuses_unknown_names(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with pytest.raises(SystemExit):
        main(["--sequence-models", "forest", "--out", str(tmp_path)])
    assert "unknown sequence model" in capsys.readouterr().err
    assert main(["--scenarios", "nonsense", "--out", str(tmp_path), "--no-plots"]) == 2
    assert "unknown scenario" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--held-out-seeds", "100"], "not in the test split"),
        (["--split", "tune", "--held-out-seeds", "10000"], "not in the tune split"),
        (["--train-seeds", "0,5000"], "not in the train split"),
    ],
)
def test_eval_cli_keeps_the_splits_apart(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    with pytest.raises(SystemExit):
        main([*args, "--out", str(tmp_path)])
    assert message in capsys.readouterr().err

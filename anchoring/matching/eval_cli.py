"""``anchor-eval``: evaluate learned matching against ground truth (Fig 4.9, Fig 4.10, sequences).

1. **Fig 4.9 table**: every classifier fitted on the training side of a 70/30 split (by
   scenario run) of the labelled pairs of the training runs, scored on the test side:
   accuracy, match precision / recall / F1, and accuracy on look-alike pairs.
2. **Fig 4.10 curves**: accuracy and F1 against the number of labelled pairs (20 … 400),
   mean ± std over repeats; the semi-supervised learners also get unlabelled pairs.
3. **Sequence metrics**: held-out scenario runs anchored end to end by
   :class:`~anchoring.management.AnchorManager` with each model: identity switches, IDF1,
   false acquisitions, spurious anchors, per scenario.

Writes ``pairs_table.csv``, ``learning_curves.csv``, ``sequences.csv`` and the plots
``learning_curves.png`` and ``sequences.png`` to ``--out``; ``--json`` prints every number.

``anchor-eval families ...`` scores every scenario family of one split instead
(:mod:`anchoring.matching.family_eval`); ``anchor-eval train ...`` retrains the match model
and chooses it on the tune split (:mod:`anchoring.matching.train`).
"""

from __future__ import annotations

import argparse
import asyncio
import csv
import json
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

from anchoring.matching.classifiers import (
    SEMI_SUPERVISED,
    SUPERVISED,
    UNLABELLED,
    ClassifierName,
    make_classifier,
)
from anchoring.matching.dataset import PairSet
from anchoring.matching.experiment import (
    TRAIN_SEEDS,
    default_cache_dir,
    held_out_scenarios,
    held_out_seeds,
    split_by_run,
    training_pairs,
    training_scenarios,
)
from anchoring.matching.metrics import SequenceScores, pair_scores, sequence_scores
from anchoring.matching.model import MatchModel, export_model, load_default_model
from anchoring.matching.train import MAX_PAIRS, sample
from anchoring.sim.scenarios.splits import Split, SplitError, split_of

LABELS: Final = (20, 40, 60, 80, 100, 150, 200, 300, 400)
REPEATS: Final = 10
UNLABELLED_POOL: Final = 2000


@dataclass(frozen=True, slots=True)
class Settings:
    split: Split
    train_seeds: tuple[int, ...]
    held_out_seeds: tuple[int, ...]
    scenarios: tuple[str, ...] | None
    labels: tuple[int, ...]
    repeats: int
    max_pairs: int
    cache_dir: Path | None
    out: Path
    plots: bool
    sequence_models: tuple[str, ...]
    progress: bool


def _bar(total: int | None, desc: str, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(
        total=total, desc=desc, unit="step", disable=not enabled, leave=False, file=sys.stderr
    )


def stratified_labels(y: NDArray[np.int64], n: int, rng: np.random.Generator) -> NDArray[np.intp]:
    """``n`` indices keeping the match rate of ``y``, with at least 2 of each class."""
    pos = np.flatnonzero(y == 1)
    neg = np.flatnonzero(y == 0)
    k = int(np.clip(round(n * len(pos) / len(y)), 2, min(n - 2, len(pos))))
    return np.concatenate(
        [rng.choice(pos, k, replace=False), rng.choice(neg, min(n - k, len(neg)), replace=False)]
    )


def pairs_table(train: PairSet, test: PairSet, settings: Settings) -> list[dict[str, Any]]:
    """Fig 4.9: each supervised classifier on the 70/30 split."""
    idx = sample(train, settings.max_pairs)
    rows = []
    alike = test.look_alike
    with _bar(len(SUPERVISED), "Fig 4.9 classifiers", settings.progress) as bar:
        for name in SUPERVISED:
            start = time.perf_counter()
            est = make_classifier(name).fit(train.X[idx], train.y[idx])
            fit_s = time.perf_counter() - start
            model = export_model(est, {"classifier": name.value})
            pred = model.predict(test.X)
            s = pair_scores(test.y, pred)
            la = pair_scores(test.y[alike], pred[alike])
            rows.append(
                {
                    "classifier": name.value,
                    "accuracy": s.accuracy,
                    "f1": s.f1,
                    "precision": s.precision,
                    "recall": s.recall,
                    "look_alike_accuracy": la.accuracy,
                    "look_alike_pairs": la.n,
                    "train_pairs": len(idx),
                    "test_pairs": s.n,
                    "fit_s": fit_s,
                }
            )
            bar.update(1)
    return rows


def learning_curves(train: PairSet, test: PairSet, settings: Settings) -> list[dict[str, Any]]:
    """Fig 4.10: accuracy / F1 against labelled pairs, mean ± std over repeats."""
    # the boosted trees' calibration folds need 3 labels of each class: not a few-label learner
    names = tuple(c for c in (*SUPERVISED, *SEMI_SUPERVISED) if c is not ClassifierName.HGB)
    rows = []
    total = len(settings.labels) * settings.repeats * len(names)
    with _bar(total, "Fig 4.10 curves", settings.progress) as bar:
        for n in settings.labels:
            results: dict[str, list[tuple[float, float]]] = {c.value: [] for c in names}
            for r in range(settings.repeats):
                rng = np.random.default_rng([n, r])
                labelled = stratified_labels(train.y, n, rng)
                rest = np.setdiff1d(np.arange(len(train)), labelled)
                pool = rng.choice(rest, min(UNLABELLED_POOL, len(rest)), replace=False)
                for name in names:
                    if name.semi_supervised:
                        X = np.concatenate([train.X[labelled], train.X[pool]])
                        y = np.concatenate(
                            [train.y[labelled], np.full(len(pool), UNLABELLED, dtype=np.int64)]
                        )
                    else:
                        X, y = train.X[labelled], train.y[labelled]
                    est = make_classifier(name, random_state=r).fit(X, y)
                    s = pair_scores(test.y, export_model(est).predict(test.X))
                    results[name.value].append((s.accuracy, s.f1))
                    bar.update(1)
            for label, values in results.items():
                acc = np.array([v[0] for v in values])
                f1 = np.array([v[1] for v in values])
                rows.append(
                    {
                        "classifier": label,
                        "labels": n,
                        "accuracy_mean": float(acc.mean()),
                        "accuracy_std": float(acc.std()),
                        "f1_mean": float(f1.mean()),
                        "f1_std": float(f1.std()),
                        "repeats": len(values),
                    }
                )
    return rows


async def anchor_sequence(model: MatchModel, frames: Sequence[Any]) -> SequenceScores:
    """Anchor one perceived scenario run in memory and score its identities."""
    from anchoring.management import AnchorManager, MemorySpace

    manager = AnchorManager(MemorySpace(), model)
    per_frame = []
    for f in frames:
        report = await manager.process(f.percepts, f.t)
        per_frame.append(
            [(oid, o.symbol) for oid, o in zip(f.labels, report.outcomes, strict=True)]
        )
    return sequence_scores(per_frame)


def sequence_metrics(models: dict[str, MatchModel], settings: Settings) -> list[dict[str, Any]]:
    """Sequence metrics of each model on the held-out runs, per scenario and in total."""
    from anchoring.sim.scenarios.cache import cached_frames

    scenarios = held_out_scenarios(settings.held_out_seeds, settings.scenarios, settings.split)
    rows = []
    with _bar(len(scenarios) * (1 + len(models)), "held-out sequences", settings.progress) as bar:
        runs = []
        for sc in scenarios:
            runs.append((sc, cached_frames(sc, seed=sc.seed, cache_dir=settings.cache_dir)))
            bar.update(1)
        for label, model in models.items():
            totals: dict[str, dict[str, float]] = {}
            for sc, frames in runs:
                s = asyncio.run(anchor_sequence(model, frames))
                for key in (sc.name, "all"):
                    t = totals.setdefault(
                        key,
                        {
                            "runs": 0,
                            "idf1_sum": 0.0,
                            "id_switches": 0,
                            "false_acquisitions": 0,
                            "spurious": 0,
                            "objects": 0,
                            "anchors": 0,
                            "observations": 0,
                        },
                    )
                    t["runs"] += 1
                    t["idf1_sum"] += s.idf1
                    for f in (
                        "id_switches",
                        "false_acquisitions",
                        "spurious",
                        "objects",
                        "anchors",
                        "observations",
                    ):
                        t[f] += getattr(s, f)
                bar.update(1)
            for scenario, t in sorted(totals.items(), key=lambda kv: kv[0] == "all"):
                rows.append(
                    {
                        "model": label,
                        "scenario": scenario,
                        "runs": int(t["runs"]),
                        "idf1": t["idf1_sum"] / t["runs"],
                        "id_switches": int(t["id_switches"]),
                        "false_acquisitions": int(t["false_acquisitions"]),
                        "spurious": int(t["spurious"]),
                        "objects": int(t["objects"]),
                        "anchors": int(t["anchors"]),
                        "observations": int(t["observations"]),
                    }
                )
    return rows


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    if not rows:
        return
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def plot_curves(path: Path, rows: list[dict[str, Any]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for name in dict.fromkeys(r["classifier"] for r in rows):
        mine = [r for r in rows if r["classifier"] == name]
        x = [r["labels"] for r in mine]
        style = "--" if ClassifierName(name).semi_supervised else "-"
        for ax, key in zip(axes, ("accuracy", "f1"), strict=True):
            m = np.array([r[f"{key}_mean"] for r in mine])
            s = np.array([r[f"{key}_std"] for r in mine])
            ax.plot(x, m, style, marker="o", ms=3, label=name)
            ax.fill_between(x, m - s, m + s, alpha=0.12)
    ticks = sorted({r["labels"] for r in rows})
    for ax, title in zip(axes, ("accuracy", "match F1"), strict=True):
        ax.set_xlabel("labelled pairs")
        ax.set_ylabel(title)
        ax.set_xscale("log")
        ax.minorticks_off()
        ax.set_xticks(ticks, [str(t) for t in ticks])
        ax.grid(alpha=0.3)
        ax.set_title(f"{title} vs labels (mean ± std)")
    axes[0].axhline(0.9, color="gray", lw=0.8, ls=":")
    axes[1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_sequences(path: Path, rows: list[dict[str, Any]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    models = list(dict.fromkeys(r["model"] for r in rows))
    scenarios = [s for s in dict.fromkeys(r["scenario"] for r in rows) if s != "all"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    width = 0.8 / max(len(models), 1)
    for k, model in enumerate(models):
        by = {r["scenario"]: r for r in rows if r["model"] == model}
        x = np.arange(len(scenarios)) + k * width
        axes[0].bar(x, [by[s]["idf1"] for s in scenarios], width, label=model)
        axes[1].bar(
            x,
            [by[s]["false_acquisitions"] + by[s]["id_switches"] for s in scenarios],
            width,
            label=model,
        )
    for ax, title in zip(axes, ("IDF1", "identity switches + false acquisitions"), strict=True):
        ax.set_xticks(np.arange(len(scenarios)) + 0.4 - width / 2, scenarios, rotation=20)
        ax.set_title(title)
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_ylim(0.8, 1.0)
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def evaluate(settings: Settings) -> dict[str, Any]:
    """Run the whole evaluation; write CSV files and plots; return every number."""
    settings.out.mkdir(parents=True, exist_ok=True)
    scenarios = training_scenarios(settings.train_seeds, settings.scenarios)
    with _bar(None, "perceiving training runs", settings.progress) as bar:
        pairs = training_pairs(scenarios, cache_dir=settings.cache_dir, progress=bar.update)
    train, test = split_by_run(pairs)
    table = pairs_table(train, test, settings)
    curves = learning_curves(train, test, settings) if settings.labels else []
    models: dict[str, MatchModel] = {}
    for name in settings.sequence_models:
        if name == "default":
            models["default"] = load_default_model()
        else:
            idx = sample(train, settings.max_pairs)
            est = make_classifier(name).fit(train.X[idx], train.y[idx])
            models[name] = export_model(est, {"classifier": name})
    sequences = sequence_metrics(models, settings) if models else []
    write_csv(settings.out / "pairs_table.csv", table)
    write_csv(settings.out / "learning_curves.csv", curves)
    write_csv(settings.out / "sequences.csv", sequences)
    if settings.plots:
        if curves:
            plot_curves(settings.out / "learning_curves.png", curves)
        if sequences:
            plot_sequences(settings.out / "sequences.png", sequences)
    return {
        "data": {
            "training_runs": len(scenarios),
            "pairs": len(pairs),
            "matches": int(pairs.y.sum()),
            "train_pairs": len(train),
            "test_pairs": len(test),
            "train_seeds": list(settings.train_seeds),
            "split": str(settings.split),
            "held_out_seeds": list(settings.held_out_seeds),
        },
        "pairs_table": table,
        "learning_curves": curves,
        "sequences": sequences,
        "out": str(settings.out),
    }


def _print_human(result: dict[str, Any]) -> None:
    d = result["data"]
    print(
        f"{d['pairs']} labelled pairs ({d['matches']} matches) from {d['training_runs']} runs; "
        f"70/30 by run: {d['train_pairs']} / {d['test_pairs']}"
    )
    print("\nFig 4.9  classifier        accuracy   F1      look-alike acc")
    for r in result["pairs_table"]:
        print(
            f"         {r['classifier']:<16} {r['accuracy']:.4f}   {r['f1']:.4f}  "
            f"{r['look_alike_accuracy']:.4f}"
        )
    if result["learning_curves"]:
        print("\nFig 4.10 accuracy (mean ± std) by labelled pairs")
        labels = sorted({r["labels"] for r in result["learning_curves"]})
        print("         " + "".join(f"{n:>14}" for n in labels))
        for name in dict.fromkeys(r["classifier"] for r in result["learning_curves"]):
            by = {r["labels"]: r for r in result["learning_curves"] if r["classifier"] == name}
            print(
                f"         {name:<16}"[:25]
                + "".join(
                    f"{by[n]['accuracy_mean']:>8.3f}±{by[n]['accuracy_std']:.3f}" for n in labels
                )
            )
    if result["sequences"]:
        print("\nSequences model        scenario      runs  IDF1    switches  false acq  spurious")
        for r in result["sequences"]:
            print(
                f"          {r['model']:<12} {r['scenario']:<13} {r['runs']:>4}  "
                f"{r['idf1']:.4f}  {r['id_switches']:>8}  {r['false_acquisitions']:>9}  "
                f"{r['spurious']:>8}"
            )
    print(f"\nSequences: the {d['split']} split, seeds {d['held_out_seeds']}")
    print(f"CSV and plots in {result['out']}")


def _ints(text: str) -> tuple[int, ...]:
    return tuple(int(v) for v in text.split(",") if v.strip())


SUBCOMMANDS: Final = {
    "families": "anchoring.matching.family_eval",
    "train": "anchoring.matching.train",
}


def main(argv: list[str] | None = None) -> int:
    import importlib

    from anchoring.store.embedded import var_dir

    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in SUBCOMMANDS:
        command: Any = importlib.import_module(SUBCOMMANDS[argv[0]])
        return int(command.main(argv[1:]))

    parser = argparse.ArgumentParser(prog="anchor-eval", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--out",
        type=Path,
        default=var_dir() / "eval",
        help="folder for CSV files and plots (default: var/eval)",
    )
    parser.add_argument(
        "--cache",
        type=Path,
        default=None,
        help="scenario frame cache (default: var/cache/scenarios)",
    )
    parser.add_argument("--no-cache", action="store_true", help="render every run again")
    parser.add_argument(
        "--split",
        type=Split,
        choices=[Split.TUNE, Split.TEST],
        default=Split.TEST,
        help="the held-out runs' split (default: test; read tune while changing code)",
    )
    parser.add_argument("--train-seeds", type=_ints, default=TRAIN_SEEDS)
    parser.add_argument(
        "--held-out-seeds", type=_ints, help="seeds of the split (default: its first 4)"
    )
    parser.add_argument(
        "--scenarios",
        type=lambda s: tuple(s.split(",")),
        default=None,
        help="comma-separated scenario names (default: all)",
    )
    parser.add_argument(
        "--labels",
        type=_ints,
        default=LABELS,
        help="label counts of the learning curves ('' to skip them)",
    )
    parser.add_argument("--repeats", type=int, default=REPEATS)
    parser.add_argument("--max-pairs", type=int, default=MAX_PAIRS)
    parser.add_argument(
        "--sequence-models",
        type=lambda s: tuple(s.split(",")),
        default=("default", "svm_rbf", "mlp"),
        help="'default' (the shipped model) and/or classifier names",
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="a small run: 2 training seeds, 1 held-out seed, 2 repeats",
    )
    parser.add_argument("--no-plots", action="store_true")
    parser.add_argument("--json", action="store_true", help="print the numbers as JSON")
    args = parser.parse_args(argv)
    for name in args.sequence_models:
        if name != "default" and name not in {c.value for c in SUPERVISED}:
            parser.error(f"unknown sequence model {name!r}")
    if args.held_out_seeds is None:
        args.held_out_seeds = held_out_seeds(args.split)
    try:
        for seed in args.train_seeds:
            if split_of(seed) is not Split.TRAIN:
                raise SplitError(f"training seed {seed} is not in the train split (0-4999)")
        for seed in args.held_out_seeds:
            if split_of(seed) is not args.split:
                raise SplitError(f"held-out seed {seed} is not in the {args.split} split")
    except SplitError as exc:
        parser.error(str(exc))
    if args.quick:
        # two training seeds: the 70/30 split is by run, and one run per scenario would all
        # land on the test side
        args.train_seeds, args.held_out_seeds = args.train_seeds[:2], args.held_out_seeds[:1]
        args.repeats, args.labels = 2, tuple(n for n in args.labels if n <= 40)
    cache = None if args.no_cache else (args.cache or default_cache_dir())
    settings = Settings(
        args.split,
        args.train_seeds,
        args.held_out_seeds,
        args.scenarios,
        args.labels,
        args.repeats,
        args.max_pairs,
        cache,
        args.out,
        not args.no_plots,
        args.sequence_models,
        progress=sys.stderr.isatty() or not args.json,
    )
    try:
        result = evaluate(settings)
    except KeyError as exc:  # an unknown scenario name
        print(f"anchor-eval: {exc.args[0]}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        _print_human(result)
    return 0


if __name__ == "__main__":
    sys.exit(main())

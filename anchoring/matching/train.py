"""``anchor-eval train``: retrain the match model, choose it on the tune split, write it with
its training report.

::

    anchor-eval train [--classifiers nu_svm_hik,hgb,mlp] [--train-runs 24] [--tune-runs 20]
                      [--families a,b] [--out FILE] [--install] [--jobs J]
                      [--cache DIR | --no-cache] [--quiet]

1. **Data**: the labelled (percept, anchor) pairs of the train split's unambiguous
   families (:func:`~anchoring.matching.experiment.training_families`), seeds
   ``0 … train-runs - 1``: rendered synthetic RGB-D sequences perceived by the real pipeline,
   with CNN-like class noise (:mod:`anchoring.matching.dataset`).
2. **Fit** each candidate classifier. A kernel model's Gram matrix is dense, so those
   (:data:`SAMPLED`) are fitted on at most ``MAX_PAIRS`` pairs: the informative ones
   (:func:`informative`, up to half) and a random sample of the rest; the others on all.
   With the ν-SVM and the MLP among them, their equal-weight mean (of ``P(match)``,
   :func:`~anchoring.matching.model.mean_of`) is a candidate too.
3. **Choose** on the tune split: each candidate anchors every tune family
   (``anchor-eval families --split tune``) and the tracking scenarios :data:`TRACKING`
   (``anchor-scenario NAME --split tune``, with the tracker), and a scale check anchors
   grocery-scale frames
   (:mod:`anchoring.sim.grocery_frames`: 10,000 anchors last seen an hour ago, 15
   re-observed and 5 new objects a frame, 40 places, generator seed 5,000). Of the candidates that
   re-observe and acquire at least :data:`SCALE_MIN` there, the one that meets the most of
   issue 11's targets on tune wins, then the best mean IDF1 over the unambiguous families
   and the tracking scenarios (ties: the cheaper per call). The
   scenario families alone hold neither hour-old anchors among thousands of look-alikes
   nor identical cups swapped by a hand: gradient-boosted trees won them and then
   re-acquired new objects as old look-alikes at scale, and an MLP won them and lost the
   ball's cup in 7.5% of the shell games.
4. **Write** the winner to ``--out`` (default ``var/models/match_model.npz``; ``--install``:
   the shipped ``anchoring/matching/data/default_match_model.npz``), its header's ``meta``
   holding the report (data, split, hyperparameters, metrics), and the whole comparison
   next to it as ``.report.json`` and ``.report.md``.

The test split is not read here: report it afterwards with ``anchor-eval families``.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

from anchoring.matching.classifiers import ClassifierName, make_classifier
from anchoring.matching.dataset import PairSet
from anchoring.matching.experiment import (
    PAIR_STRIDE,
    default_cache_dir,
    split_by_run,
    training_families,
    training_pairs,
    training_scenarios,
)
from anchoring.matching.metrics import pair_scores
from anchoring.matching.model import MatchModel, default_model_path, export_model

DEFAULT_CLASSIFIER = ClassifierName.NU_SVM_HIK
CANDIDATES: Final = (ClassifierName.NU_SVM_HIK, ClassifierName.HGB, ClassifierName.MLP)
MAX_PAIRS = 6000
TRAIN_RUNS: Final = 24
TUNE_RUNS: Final = 20
# Gram-matrix models: fitted on a sample (module docs).
SAMPLED: Final = frozenset(
    {ClassifierName.NU_SVM_HIK, ClassifierName.SVM_RBF, ClassifierName.KNN,
     ClassifierName.SELF_TRAINING, ClassifierName.LABEL_SPREADING}
)  # fmt: skip
STALE_TIME_SIM: Final = 0.5  # Eq 4.5 below 0.5: the anchor was unseen for seconds
SCALE_ANCHORS: Final = 10_000
SCALE_SEED: Final = 5_000  # the grocery generator's tune seed (bench.matching reports 10,000)
SCALE_MIN: Final = 0.95
# Tracking scenarios in the choice: (name, swaps), scored by IDF1 like the families.
TRACKING: Final = (("apple_hand", None), ("shell_game", 10))


def informative(pairs: PairSet) -> NDArray[np.bool_]:
    """Pairs near the decision boundary, which random samples of a sequence rarely hold.

    Matches whose anchor was not seen just before, moved, looks different (partial view,
    new light) or was classified differently; non-matches that look alike (colour and
    size); and every pair with an anchor unseen for seconds (a return, or another object
    put where it stood: one frame per event, lost among thousands of easy pairs).
    """
    X, y = pairs.X, pairs.y
    hard_match = (y == 1) & (
        (X[:, 4] < 0.5) | (X[:, 2] < 0.9) | (X[:, 3] < 0.8) | (X[:, 1] < 0.85) | (X[:, 0] < 0.3)
    )
    look_alike = (y == 0) & (X[:, 1] > 0.8) & (X[:, 3] > 0.7)
    stale = X[:, 4] < STALE_TIME_SIM
    return np.asarray(hard_match | look_alike | stale, dtype=bool)


def sample(pairs: PairSet, n: int, seed: int = 0) -> NDArray[np.intp]:
    """Indices of at most ``n`` pairs: the :func:`informative` ones (up to half), then random."""
    if len(pairs) <= n:
        return np.arange(len(pairs))
    rng = np.random.default_rng(seed)
    hard = np.flatnonzero(informative(pairs))
    if len(hard) > n // 2:
        hard = rng.choice(hard, size=n // 2, replace=False)
    rest = np.setdiff1d(np.arange(len(pairs)), hard)
    fill = rng.choice(rest, size=n - len(hard), replace=False)
    return np.sort(np.concatenate([hard, fill]))


def fit(name: ClassifierName, pairs: PairSet, *, max_pairs: int = MAX_PAIRS, seed: int = 0) -> Any:
    """Fit classifier ``name`` on ``pairs`` (a sample of ``max_pairs`` for :data:`SAMPLED`)."""
    idx = sample(pairs, max_pairs, seed) if name in SAMPLED else np.arange(len(pairs))
    return make_classifier(name, random_state=seed).fit(pairs.X[idx], pairs.y[idx])


def _json_safe(params: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in params.items():
        if isinstance(value, bool | int | float | str) or value is None:
            out[key] = value
        elif not callable(value) and not hasattr(value, "get_params"):
            out[key] = str(value)
        else:
            out[key] = getattr(value, "__name__", type(value).__name__)
    return out


def train(
    name: ClassifierName,
    pairs: PairSet,
    *,
    seeds: Sequence[int],
    families: Sequence[str],
    max_pairs: int = MAX_PAIRS,
) -> tuple[MatchModel, MatchModel]:
    """Check ``name`` on a 70/30 split of ``pairs`` by run, then fit it on all of them.

    Returns:
        the model fitted on all pairs, and the one fitted on the 70% side (its check).
    """
    from sklearn import __version__ as sklearn_version

    train_side, test_side = split_by_run(pairs)
    checked = export_model(fit(name, train_side, max_pairs=max_pairs))
    check = pair_scores(test_side.y, checked.predict(test_side.X))
    estimator = fit(name, pairs, max_pairs=max_pairs)
    meta = {
        "classifier": name.value,
        "trained": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        "sklearn": sklearn_version,
        "hyperparameters": _json_safe(estimator.get_params(deep=True)),
        "data": {
            "split": "train",
            "scenarios": sorted(families),
            "seeds": [min(seeds), max(seeds)],
            "runs": len(families) * len(seeds),
            "pair_stride": PAIR_STRIDE,
            "pairs": len(pairs),
            "matches": int(pairs.y.sum()),
            "fitted_on": int(min(len(pairs), max_pairs)) if name in SAMPLED else len(pairs),
        },
        "split_70_30": {"accuracy": check.accuracy, "f1": check.f1, "test_pairs": check.n},
    }
    return export_model(estimator, meta), checked


MEAN: Final = (ClassifierName.NU_SVM_HIK, ClassifierName.MLP)  # members of the mean candidate


def mean_candidate(members: Sequence[tuple[MatchModel, MatchModel]], pairs: PairSet) -> MatchModel:
    """The equal-weight mean of the members' ``P(match)`` (fitted, checked pairs), checked
    on the same 70/30 split."""
    from anchoring.matching.model import mean_of

    _, test_side = split_by_run(pairs)
    check = pair_scores(test_side.y, mean_of([c for _, c in members]).predict(test_side.X))
    first = members[0][0].meta
    meta = {
        "classifier": "+".join(str(m.meta["classifier"]) for m, _ in members),
        "trained": first["trained"],
        "sklearn": first["sklearn"],
        "hyperparameters": {"weights": "equal", "members": [m.meta for m, _ in members]},
        "data": first["data"],
        "split_70_30": {"accuracy": check.accuracy, "f1": check.f1, "test_pairs": check.n},
    }
    return mean_of([m for m, _ in members], meta=meta)


def call_cost_us(model: MatchModel, pairs: int, *, repeats: int = 300) -> float:
    """Median microseconds of one decision call on ``pairs`` similarity vectors."""
    X = np.random.default_rng(0).random((pairs, 6))
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        model.decision_function(X)
        times.append(time.perf_counter() - start)
    return float(np.median(times) * 1e6)


def scale_check(
    model: MatchModel,
    *,
    anchors: int = SCALE_ANCHORS,
    seed: int = SCALE_SEED,
    visits: int = 40,
    per_visit: int = 10,
) -> dict[str, float]:
    """Re-observation and new-object accuracy on grocery-scale warm frames (module docs).

    40 visits hold 200 new objects and 600 re-observed anchors: with 10 (50 new objects)
    one object is 2 points, and the same ν-SVM measured 0.92 there and 0.965 on 40.
    """
    import asyncio

    from scipy.spatial import cKDTree

    from anchoring.management import AnchorManager, MemorySpace
    from anchoring.sim.grocery import generate_anchors
    from anchoring.sim.grocery_frames import NewObjects, run_warm, spread, warm_frames

    space_anchors, _ = spread(generate_anchors(anchors, seed=seed), seed)
    space = MemorySpace()
    space.load(space_anchors)
    manager = AnchorManager(space, model)
    try:
        t0 = max(a.last_seen for a in space_anchors) + 3600.0
        tree = cKDTree(np.array([a.position for a in space_anchors]))
        frames = warm_frames(
            space_anchors, NewObjects(space_anchors, seed), tree, np.random.default_rng(seed),
            t0, visits=visits, per_visit=per_visit,
        )  # fmt: skip
        result = asyncio.run(run_warm(manager, frames))
    finally:
        manager.close()
    return {
        "anchors": anchors,
        "seed": seed,
        "frames": len(frames),
        "reobserved": float(result["reobserved_accuracy"]),
        "new_acquired": float(result["new_acquired"]),
        "new_followed": float(result["new_followed"]),
    }


@dataclass(frozen=True, slots=True)
class Candidate:
    """One trained classifier and how it did on the tune split."""

    name: str  # the classifier, or the members of a mean ("nu_svm_hik+mlp")
    model: MatchModel
    tune: dict[str, Any]  # anchor-eval families' summary
    idf1_mean: float  # over the unambiguous tune families and the tracking scenarios
    cost_us: dict[str, float]
    scale: dict[str, float]
    tracking: dict[str, dict[str, Any]]  # anchor-scenario's aggregate per scenario

    @property
    def holds_at_scale(self) -> bool:
        return min(self.scale["reobserved"], self.scale["new_acquired"]) >= SCALE_MIN


def _tune(
    model: MatchModel,
    path: Path,
    runs: int,
    *,
    names: Sequence[str] | None,
    cache: Path | None,
    jobs: int,
    progress: bool,
) -> tuple[dict[str, Any], list[float]]:
    from anchoring.matching.family_eval import evaluate, plan, summary
    from anchoring.sim.scenarios import AMBIGUOUS
    from anchoring.sim.scenarios.splits import Split

    model.save(path)
    run = plan(Split.TUNE, runs, names=names, model=path, cache=cache, jobs=jobs)
    scores, _ = evaluate(run, progress=progress)
    clear = [s.idf1 for name, s in scores.items() if name in run.families and name not in AMBIGUOUS]
    return summary(run, scores), clear


def tracking_tune(
    model: MatchModel, runs: int, *, cache: Path | None, progress: bool = True
) -> dict[str, dict[str, Any]]:
    """Each :data:`TRACKING` scenario over ``runs`` tune seeds, with the tracker."""
    from anchoring.sim.scenarios.splits import Split, first_seed
    from anchoring.tracking.cli import run_scenarios
    from anchoring.tracking.evaluate import aggregate

    out = {}
    for name, swaps in TRACKING:
        results = run_scenarios(
            name, runs=runs, seed=first_seed(Split.TUNE), modes=["tracker"], swaps=swaps,
            cache=cache, progress=progress, model=model,
        )  # fmt: skip
        out[name if swaps is None else f"{name}_{swaps}"] = aggregate(results["tracker"])
    return out


def compare(
    names: Sequence[ClassifierName],
    *,
    train_runs: int = TRAIN_RUNS,
    tune_runs: int = TUNE_RUNS,
    work: Path,
    families: Sequence[str] | None = None,
    cache: Path | None = None,
    jobs: int = 1,
    progress: bool = True,
) -> list[Candidate]:
    """Train each of ``names`` on the train split and score it on the tune split (on
    ``families`` only, when given: a quick check; by default every family of each split).

    Raises:
        KeyError: an unknown family. SplitError: a test-only family.
    """
    from tqdm import tqdm

    from anchoring.sim.scenarios import AMBIGUOUS, BUILDERS
    from anchoring.sim.scenarios.splits import Split, check_family

    for family in families or ():
        if family not in BUILDERS:
            raise KeyError(f"unknown scenario {family!r}; known: {', '.join(BUILDERS)}")
        check_family(Split.TRAIN, family)
        check_family(Split.TUNE, family)
    if families and all(f in AMBIGUOUS for f in families):
        raise ValueError("no unambiguous family to train on")
    seeds = tuple(range(train_runs))
    tune_families = tuple(families) if families else None
    families = [f for f in families if f not in AMBIGUOUS] if families else training_families()
    scenarios = training_scenarios(seeds, families)
    with tqdm(desc="perceiving training runs", unit="frame", disable=not progress,
              file=sys.stderr) as bar:  # fmt: skip
        pairs = training_pairs(scenarios, cache_dir=cache, progress=bar.update)
    out = []
    trained = {name: train(name, pairs, seeds=seeds, families=families) for name in names}
    models = {name.value: model for name, (model, _) in trained.items()}
    if all(m in trained for m in MEAN):
        mean = mean_candidate([trained[m] for m in MEAN], pairs)
        models[str(mean.meta["classifier"])] = mean
    for label, model in models.items():
        tune, idf1s = _tune(
            model, work / f"{label}.npz", tune_runs, names=tune_families, cache=cache,
            jobs=jobs, progress=progress,
        )  # fmt: skip
        tracking = tracking_tune(model, tune_runs, cache=cache, progress=progress)
        idf1 = float(np.mean([*idf1s, *(t["idf1"] for t in tracking.values())]))
        cost = {f"{n}_pairs": call_cost_us(model, n) for n in (16, 64)}
        out.append(Candidate(label, model, tune, idf1, cost, scale_check(model), tracking))
    return out


TARGET: Final = 0.97  # issue 11: acquire and re-acquire per unambiguous family
TRACKING_TARGETS: Final = {
    "apple_hand": ("kept_rate", 0.99),
    "shell_game_10": ("cup_right_rate", 0.95),
}


def targets_met(candidate: Candidate) -> int:
    """How many of issue 11's targets the candidate meets on the tune split."""
    from anchoring.sim.scenarios import AMBIGUOUS

    met = 0
    for name, s in candidate.tune["families"].items():
        if name == "all" or name in AMBIGUOUS:
            continue
        rates = [s["acquire"]["accuracy"], s["reacquire"]["accuracy"]]
        met += all(r is None or r >= TARGET for r in rates)
    for name, (key, target) in TRACKING_TARGETS.items():
        met += candidate.tracking.get(name, {}).get(key, 0.0) >= target
    return met


def best(candidates: Sequence[Candidate]) -> Candidate:
    """Of the candidates that hold at scale (all of them if none does), the one that meets
    the most targets on tune, then the best mean IDF1 (within 1e-4: the cheaper call)."""
    pool = [c for c in candidates if c.holds_at_scale] or list(candidates)
    most = max(targets_met(c) for c in pool)
    pool = [c for c in pool if targets_met(c) == most]
    top = max(c.idf1_mean for c in pool)
    near = [c for c in pool if c.idf1_mean >= top - 1e-4]
    return min(near, key=lambda c: c.cost_us["64_pairs"])


def report_markdown(candidates: Sequence[Candidate], chosen: Candidate) -> str:
    families = [f for f in candidates[0].tune["families"] if f != "all"]

    def row(label: str, cells: Sequence[str]) -> str:
        return f"| {label} | " + " | ".join(cells) + " |"

    first = candidates[0].tune
    lines = [
        f"Tune split, {first['runs_per_family']} runs per family "
        f"(seeds {first['seeds'][0]}-{first['seeds'][1]}); "
        f"chosen: **{chosen.name}** (of those that hold at scale, the one meeting the "
        "most targets, then the best mean IDF1 over the unambiguous families and the "
        "tracking scenarios)",
        "",
        row("", [c.name for c in candidates]),
        "|---|" + "---:|" * len(candidates),
        row("tune targets met", [str(targets_met(c)) for c in candidates]),
        row(
            "mean IDF1 (unambiguous families, tracking)", [f"{c.idf1_mean:.4f}" for c in candidates]
        ),
        row(
            "70/30 pair accuracy (train split)",
            [f"{c.model.meta['split_70_30']['accuracy']:.4f}" for c in candidates],
        ),
        row(
            f"scale check ({SCALE_ANCHORS:,} anchors): re-observed / new acquired",
            [f"{c.scale['reobserved']:.3f} / {c.scale['new_acquired']:.3f}" for c in candidates],
        ),
        row(
            "µs per call, 16 / 64 pairs",
            [f"{c.cost_us['16_pairs']:.0f} / {c.cost_us['64_pairs']:.0f}" for c in candidates],
        ),
    ]
    for t in candidates[0].tracking:
        key = "cup_right_rate" if "shell" in t else "kept_rate"
        label = "ball's cup right" if "shell" in t else "apple keeps its anchor"
        lines.append(
            row(
                f"{t} ({label} / IDF1)",
                [
                    f"{c.tracking[t].get(key, 0):.3f} / {c.tracking[t]['idf1']:.3f}"
                    for c in candidates
                ],
            )
        )
    for f in families:
        cells = []
        for c in candidates:
            s = c.tune["families"][f]
            acq, reacq = s["acquire"]["accuracy"], s["reacquire"]["accuracy"]
            cells.append(
                f"{acq:.3f} / {reacq:.3f} / {s['idf1']:.3f}"
                if acq is not None and reacq is not None
                else f"— / — / {s['idf1']:.3f}"
            )
        lines.append(row(f"{f} (acquire / re-acquire / IDF1)", cells))
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    from anchoring.errors import AnchoringError
    from anchoring.store.embedded import var_dir

    parser = argparse.ArgumentParser(prog="anchor-eval train", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--classifiers",
        type=lambda s: tuple(ClassifierName(v) for v in s.split(",")),
        default=CANDIDATES,
        help="comma-separated candidates (default: nu_svm_hik,hgb,mlp)",
    )
    parser.add_argument(
        "--families",
        type=lambda s: tuple(s.split(",")),
        help="train and tune on these families only (default: every family of each split)",
    )
    parser.add_argument("--train-runs", type=int, default=TRAIN_RUNS, help="seeds per family")
    parser.add_argument("--tune-runs", type=int, default=TUNE_RUNS, help="seeds per family")
    parser.add_argument("--out", type=Path, default=var_dir() / "models" / "match_model.npz")
    parser.add_argument("--install", action="store_true", help="write the shipped model instead")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--cache", type=Path, help="frame cache (default var/cache/scenarios)")
    parser.add_argument("--no-cache", action="store_true")
    parser.add_argument("--quiet", action="store_true")
    try:
        args = parser.parse_args(argv)
    except ValueError as exc:  # an unknown classifier name
        parser.error(str(exc))
    if not 1 <= args.train_runs <= 5_000 or args.tune_runs < 1:
        parser.error("--train-runs must be 1-5000 (the train split) and --tune-runs >= 1")
    out = default_model_path() if args.install else args.out
    work = var_dir() / "models" / "candidates"
    work.mkdir(parents=True, exist_ok=True)
    cache = None if args.no_cache else (args.cache or default_cache_dir())
    try:
        candidates = compare(
            args.classifiers, train_runs=args.train_runs, tune_runs=args.tune_runs, work=work,
            families=args.families, cache=cache, jobs=max(1, args.jobs), progress=not args.quiet,
        )  # fmt: skip
    except (KeyError, ValueError) as exc:  # an unknown or test-only family
        print(f"anchor-eval train: {exc.args[0]}", file=sys.stderr)
        return 2
    except AnchoringError as exc:
        print(f"anchor-eval train: {exc}", file=sys.stderr)
        return 1
    chosen = best(candidates)
    report = {
        "chosen": chosen.name,
        "rule": f"of the candidates re-observing and acquiring >= {SCALE_MIN} in the scale "
        "check, the one meeting the most tune targets, then the best mean IDF1 over the "
        "unambiguous tune families and the tracking scenarios; ties to the cheaper call",
        "candidates": [
            {"classifier": c.name, "meta": dict(c.model.meta), "tune": c.tune,
             "idf1_mean": c.idf1_mean, "call_us": c.cost_us, "scale_check": c.scale,
             "tracking": c.tracking}
            for c in candidates
        ],
    }  # fmt: skip
    model = MatchModel(
        chosen.model.kind,
        chosen.model.params,
        chosen.model.arrays,
        {**chosen.model.meta, "tune": {"idf1_mean": chosen.idf1_mean, "call_us": chosen.cost_us,
                                       "scale_check": chosen.scale,
                                       "tracking": chosen.tracking,
                                       "families": chosen.tune["families"]}},
    )  # fmt: skip
    path = model.save(out)
    path.with_suffix(".report.json").write_text(json.dumps(report, indent=1))
    markdown = report_markdown(candidates, chosen)
    path.with_suffix(".report.md").write_text(markdown)
    print(markdown)
    print(f"{path}: {path.stat().st_size} bytes, {chosen.name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

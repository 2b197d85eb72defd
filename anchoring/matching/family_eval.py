"""``anchor-eval families``: every scenario family of one split, anchored and scored per family.

::

    anchor-eval families [--split train|tune|test] [--runs N] [--seed S] [--families a,b]
                         [--no-tracker] [--model FILE] [--jobs J] [--cache DIR | --no-cache]
                         [--why] [--out DIR] [--no-plot] [--json] [--quiet]

Each family of the split (:mod:`anchoring.sim.scenarios.splits`; default ``test``) is
rendered and perceived ``--runs`` times (seeds from the split's first, or ``S``), written as
the lines of a recording and read back, then anchored exactly as ``anchor-replay --local``
anchors a recording (the shipped model and the tracker, a fresh anchor space per run) and
scored by :mod:`anchoring.replay.scoring`: acquire and re-acquire accuracy, their confusion,
identity switches and IDF1, per family. Writes ``families-SPLIT.json``, ``.md`` and ``.png``
(accuracy by family) to ``--out`` (default ``var/eval``). With ``--why``, each object's
first wrong decision is blamed on the pre-filter or the model
(:mod:`anchoring.matching.attribution`), and the table of causes is added.
"""

from __future__ import annotations

import argparse
import asyncio
import dataclasses
import json
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

from anchoring.matching.attribution import FirstError, blame_table
from anchoring.replay.recording import RecordedFrame, frame_line, parse_line
from anchoring.replay.scoring import ALL, FamilyScores, score, scores_table
from anchoring.sim.scenarios.families import AMBIGUOUS, BUILDERS
from anchoring.sim.scenarios.runner import ScenarioFrame
from anchoring.sim.scenarios.splits import Split, SplitError, check_family, families, seeds

TARGET: Final = 0.97  # issue 11: acquire, re-acquire and IDF1 on the test split


@dataclass(frozen=True, slots=True)
class FamilyRun:
    """What to evaluate: families of one split, ``runs`` seeds each from ``start``."""

    split: Split
    families: tuple[str, ...]
    runs: int
    start: int
    tracker: bool = True
    model: Path | None = None
    cache: Path | None = None
    jobs: int = 1
    why: bool = False


def plan(
    split: Split,
    runs: int,
    *,
    names: Sequence[str] | None = None,
    start: int | None = None,
    **options: Any,
) -> FamilyRun:
    """The evaluation of ``names`` (default: every family the split holds).

    Raises:
        SplitError: a seed or a family outside the split.
        KeyError: an unknown family.
    """
    chosen = tuple(names) if names else families(split, BUILDERS)
    for name in chosen:
        if name not in BUILDERS:
            raise KeyError(f"unknown scenario {name!r}; known: {', '.join(BUILDERS)}")
        check_family(split, name)
    first = seeds(split, runs, start).start
    return FamilyRun(split, chosen, runs, first, **options)


def _recorded(name: str, seed: int, frames: Sequence[ScenarioFrame]) -> Iterator[RecordedFrame]:
    """The run as the lines of a recording, read back as ``anchor-replay`` reads them."""
    for f in frames:
        line = frame_line(f.percepts, f.labels, stamp=f.t, family=name, run=f"{name}-{seed}")
        yield parse_line(json.dumps(line), f.index + 1)


def evaluate(
    run: FamilyRun, *, progress: bool = True
) -> tuple[dict[str, FamilyScores], list[FirstError] | None]:
    """Perceive, anchor and score every run of ``run``; scores per family and :data:`ALL`,
    and with ``run.why`` each object's first wrong decision.

    Raises:
        MatchModelError: the model cannot be loaded.
    """
    from tqdm import tqdm

    from anchoring.matching.attribution import replay_attributed
    from anchoring.replay.cli import replay_local
    from anchoring.tracking.cli import perceived_run

    tasks = [
        (name, seed, None, str(run.cache) if run.cache else None)
        for name in run.families
        for seed in range(run.start, run.start + run.runs)
    ]
    recorded: list[RecordedFrame] = []
    bar = tqdm(total=len(tasks), desc=f"{run.split} runs", unit="run", disable=not progress,
               file=sys.stderr)  # fmt: skip
    pool = ProcessPoolExecutor(max_workers=run.jobs) if run.jobs > 1 else None
    try:
        results = pool.map(perceived_run, tasks) if pool is not None else map(perceived_run, tasks)
        for (name, seed, _, _), frames in zip(tasks, results, strict=True):
            recorded.extend(_recorded(name, seed, frames))
            bar.update(1)
    finally:
        bar.close()
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    if run.why:
        outcomes, errors = asyncio.run(
            replay_attributed(recorded, tracker=run.tracker, model_path=run.model)
        )
        return score(recorded, outcomes), errors
    outcomes = asyncio.run(replay_local(recorded, tracker=run.tracker, model_path=run.model))
    return score(recorded, outcomes), None


def summary(
    run: FamilyRun, scores: dict[str, FamilyScores], errors: Sequence[FirstError] | None = None
) -> dict[str, Any]:
    """Every number, with the split and the targets it is checked against."""
    why = {"first_errors": [dataclasses.asdict(e) for e in errors]} if errors is not None else {}
    return {
        "split": str(run.split),
        "runs_per_family": run.runs,
        "seeds": [run.start, run.start + run.runs - 1],
        "tracker": run.tracker,
        "model": str(run.model) if run.model else "shipped",
        "ambiguous": sorted(AMBIGUOUS & set(run.families)),
        "target": TARGET,
        "families": {k: v.as_dict() for k, v in scores.items()},
        **why,
    }


def markdown(
    run: FamilyRun, scores: dict[str, FamilyScores], errors: Sequence[FirstError] | None = None
) -> str:
    ambiguous = ", ".join(sorted(AMBIGUOUS & set(run.families))) or "none"
    why = (
        f"\nWhy (each object's first wrong decision):\n\n{blame_table(errors)}\n"
        if errors is not None
        else ""
    )
    return (
        f"{run.split} split: {run.runs} runs per family, seeds {run.start}-"
        f"{run.start + run.runs - 1}, {'with' if run.tracker else 'without'} the tracker; "
        f"ambiguous (no target): {ambiguous}\n\n{scores_table(scores)}\n{why}"
    )


def plot(path: Path, run: FamilyRun, scores: dict[str, FamilyScores]) -> None:
    """Acquire, re-acquire accuracy and IDF1 by family, the target drawn across."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    names = [n for n in scores if n != ALL] + [ALL]
    metrics: tuple[tuple[str, Callable[[FamilyScores], float | None]], ...] = (
        ("acquire", lambda s: s.acquire_accuracy),
        ("re-acquire", lambda s: s.reacquire_accuracy),
        ("IDF1", lambda s: s.idf1),
    )
    fig, ax = plt.subplots(figsize=(max(8.0, 0.75 * len(names) + 2), 4.2))
    x = np.arange(len(names))
    width = 0.27
    for k, (label, get) in enumerate(metrics):
        values = [get(scores[n]) for n in names]
        ax.bar(x + (k - 1) * width, [v if v is not None else 0.0 for v in values], width,
               label=label)  # fmt: skip
    ax.axhline(TARGET, color="black", lw=0.8, ls="--", label=f"target {TARGET:.0%}")
    ax.set_xticks(x, [f"{n}*" if n in AMBIGUOUS else n for n in names], rotation=30, ha="right")
    lowest = min((v for n in names for _, get in metrics if (v := get(scores[n])) is not None),
                 default=1.0)  # fmt: skip
    ax.set_ylim(min(0.8, lowest - 0.02), 1.005)
    ax.set_ylabel("accuracy")
    ax.set_title(f"Anchoring by family, {run.split} split ({run.runs} runs each; * ambiguous)")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    from anchoring.errors import AnchoringError
    from anchoring.matching.experiment import default_cache_dir
    from anchoring.store.embedded import var_dir

    parser = argparse.ArgumentParser(
        prog="anchor-eval families", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--split", type=Split, choices=list(Split), default=Split.TEST)
    parser.add_argument("--runs", type=int, default=20, help="runs per family (default 20)")
    parser.add_argument("--seed", type=int, help="first seed (default: the split's first)")
    parser.add_argument(
        "--families", type=lambda s: tuple(s.split(",")), help="comma-separated (default: all)"
    )
    parser.add_argument("--no-tracker", action="store_true", help="anchor without the tracker")
    parser.add_argument("--model", type=Path, help="this match model file, not the shipped one")
    parser.add_argument("--jobs", type=int, default=1, help="processes perceiving runs")
    parser.add_argument("--cache", type=Path, help="frame cache (default var/cache/scenarios)")
    parser.add_argument("--no-cache", action="store_true")
    parser.add_argument(
        "--why", action="store_true", help="blame first wrong decisions: pre-filter or model"
    )
    parser.add_argument("--out", type=Path, default=var_dir() / "eval")
    parser.add_argument("--no-plot", action="store_true")
    parser.add_argument("--json", action="store_true", help="print every number as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    cache = None if args.no_cache else (args.cache or default_cache_dir())
    try:
        run = plan(
            args.split, args.runs, names=args.families, start=args.seed,
            tracker=not args.no_tracker, model=args.model, cache=cache, jobs=max(1, args.jobs),
            why=args.why,
        )  # fmt: skip
    except (SplitError, KeyError) as exc:
        print(f"anchor-eval families: {exc.args[0]}", file=sys.stderr)
        return 2
    try:
        scores, errors = evaluate(run, progress=not args.quiet)
    except AnchoringError as exc:
        print(f"anchor-eval families: {exc}", file=sys.stderr)
        return 1
    args.out.mkdir(parents=True, exist_ok=True)
    doc = summary(run, scores, errors)
    text = markdown(run, scores, errors)
    stem = args.out / f"families-{run.split}"
    stem.with_suffix(".json").write_text(json.dumps(doc, indent=1))
    stem.with_suffix(".md").write_text(text)
    if not args.no_plot:
        plot(stem.with_suffix(".png"), run, scores)
    print(json.dumps(doc, indent=1) if args.json else text)
    return 0

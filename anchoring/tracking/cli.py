"""``anchor-scenario``: run ground-truth scenarios through perception, anchoring and tracking.

::

    anchor-scenario NAME [--split train|tune|test] [--runs N] [--seed S] [--json]
                    [--no-tracker | --compare] [--swaps K] [--jobs J] [--cache DIR | --no-cache]
                    [--plot FILE] [--out FILE] [--view] [--record FILE]

``NAME`` is a tracking scenario (``apple_hand``, ``shell_game``, ``leave_view``,
``taken_away``) or a matching one (``twins``, ``leave_return``, ``moved_unseen``,
``lighting``, ``mixed``, ``pan`` and the harder families of
:mod:`anchoring.sim.scenarios.hard`); ``anchor-scenario list`` lists them. Runs are drawn
from one split of the evaluation protocol (:mod:`anchoring.sim.scenarios.splits`; default
``test``, seeds from 10,000; read ``tune`` while you change code): run ``i`` uses seed
``S + i``, ``S`` the split's first seed unless given, and every seed must lie in the split.
Every run is rendered and perceived by the real pipeline (cached per run under
``var/cache/scenarios``), then anchored frame by frame by the real manager, with the
:class:`~anchoring.tracking.AnchorTracker` (default), without it (``--no-tracker``) or both on
the same frames (``--compare``); ``--view`` tells the tracker the camera's frustum each
frame (a robot knows its camera pose) instead of estimating it. The summary counts identity
switches in every scenario and the scenario's own checks (:mod:`anchoring.tracking.evaluate`);
``--json`` prints every number, per run too. ``--record FILE`` writes the runs' perceived
frames, with the ground truth, as a recording for ``anchor-replay`` instead.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from anchoring.matching.model import MatchModel
from anchoring.sim.scenarios.families import BUILDERS, build
from anchoring.sim.scenarios.library import Scenario
from anchoring.sim.scenarios.runner import ScenarioFrame
from anchoring.sim.scenarios.splits import Split, SplitError, check_family, seeds
from anchoring.sim.scenarios.unobserved import TRACKING_BUILDERS, build_tracking
from anchoring.tracking.evaluate import RunResult, aggregate, cache_dir_for, run_once
from anchoring.tracking.tracker import AnchorTracker
from anchoring.tracking.view import CameraView

MODES = {"tracker": True, "no_tracker": False}


def scenario_names() -> list[str]:
    return [*TRACKING_BUILDERS, *BUILDERS]


def make_scenario(name: str, seed: int, swaps: int | None) -> Scenario:
    """The scenario ``name`` for ``seed``.

    Raises:
        KeyError: unknown name.
        ValueError: ``swaps`` for another scenario than the shell game.
    """
    if name in TRACKING_BUILDERS:
        return build_tracking(name, seed, swaps=swaps)
    if swaps is not None:
        raise ValueError("--swaps applies to the shell game only")
    return build(name, seed)


def camera_view_at(scenario: Scenario) -> Callable[[float], CameraView]:
    """The scenario's camera at a frame time (``start_stamp + t``), as a tracker's view."""
    sequence = scenario.sequence
    camera_at = getattr(sequence, "camera_at", None)

    def view_at(stamp: float) -> CameraView:
        t = stamp - sequence.start_stamp
        camera = camera_at(t) if camera_at is not None else sequence.camera
        return CameraView(camera.position, camera.rotation(), camera.intrinsics)

    return view_at


def make_tracker(scenario: Scenario, *, view: bool = False) -> AnchorTracker:
    """The tracker of a run; ``view``: it is told the camera's frustum every frame."""
    return AnchorTracker(view_at=camera_view_at(scenario) if view else None)


def perceived_run(args: tuple[str, int, int | None, str | None]) -> list[ScenarioFrame]:
    """Render and perceive one run (in a worker process when ``--jobs`` > 1)."""
    from anchoring.sim.scenarios.cache import cached_frames

    name, seed, swaps, cache = args
    scenario = make_scenario(name, seed, swaps)
    cache_dir = cache_dir_for(scenario, Path(cache)) if cache else None
    return cached_frames(scenario, seed=seed, cache_dir=cache_dir)


def _bar(total: int, desc: str, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="run", disable=not enabled, file=sys.stderr)


def run_scenarios(
    name: str,
    *,
    runs: int,
    seed: int,
    modes: Sequence[str],
    swaps: int | None = None,
    cache: Path | None = None,
    jobs: int = 1,
    progress: bool = True,
    view: bool = False,
    model: MatchModel | None = None,
) -> dict[str, list[RunResult]]:
    """Run ``runs`` seeded runs of scenario ``name`` in each mode (``tracker``, ``no_tracker``),
    matched by ``model`` (default: the shipped one).

    Raises:
        KeyError, ValueError: as :func:`make_scenario`.
    """
    make_scenario(name, seed, swaps)  # fail early on a bad name
    results: dict[str, list[RunResult]] = {m: [] for m in modes}
    tasks = [(name, seed + i, swaps, str(cache) if cache else None) for i in range(runs)]
    with _bar(runs, name, progress) as bar:
        if jobs > 1:
            pool = ProcessPoolExecutor(max_workers=jobs)
            frame_sets = pool.map(perceived_run, tasks)
        else:
            pool = None
            frame_sets = map(perceived_run, tasks)
        try:
            for task, frames in zip(tasks, frame_sets, strict=True):
                scenario = make_scenario(name, task[1], swaps)
                for mode in modes:
                    tracker = make_tracker(scenario, view=view) if MODES[mode] else None
                    results[mode].append(run_once(scenario, frames, tracker=tracker, model=model))
                bar.update(1)
                last = results[modes[0]][-1]
                bar.set_postfix(switches=last.scores.id_switches)
        finally:
            if pool is not None:
                pool.shutdown(cancel_futures=True)
    return results


RUN_GAP_S = 60.0  # between the recorded runs


def record_scenarios(
    name: str,
    path: Path,
    *,
    runs: int,
    seed: int,
    swaps: int | None = None,
    cache: Path | None = None,
    progress: bool = True,
) -> int:
    """Write ``runs`` seeded runs of scenario ``name`` as one recording (one ``run`` per seed,
    ``family`` = the scenario, each run's stamps after the previous run's); return the
    number of frames.

    Raises:
        KeyError, ValueError: as :func:`make_scenario`.
        OSError: the file cannot be written.
    """
    from anchoring.replay.recording import frame_line, write_recording

    make_scenario(name, seed, swaps)
    path.parent.mkdir(parents=True, exist_ok=True)
    count, offset = 0, 0.0
    with path.open("w", encoding="utf-8") as out, _bar(runs, name, progress) as bar:
        for i in range(runs):
            frames = perceived_run((name, seed + i, swaps, str(cache) if cache else None))
            if not frames:
                continue
            shift = offset - frames[0].t if i else 0.0
            count += write_recording(
                (
                    frame_line(f.percepts, f.labels, stamp=f.t + shift, family=name,
                               run=str(seed + i))
                    for f in frames
                ),
                out,
            )  # fmt: skip
            offset = frames[-1].t + shift + RUN_GAP_S
            bar.update(1)
    return count


_LABELS = {
    "id_switches": "identity switches",
    "false_acquisitions": "false acquisitions",
    "idf1": "IDF1 (mean)",
    "false_lost": "lost while still on the table",
    "kept_rate": "apple keeps its anchor",
    "new_anchor_rate": "ends with a new apple anchor",
    "error_before_seen_m_mean": "tracked position error before seen again (m)",
    "cup_right_rate": "ball's cup right",
    "p_true_mean": "probability given to the right cup",
    "reveal_kept_rate": "ball keeps its anchor when revealed",
    "p_lifted_end_mean": "probability left on a lifted empty cup",
    "kept_rate_mean": "objects keep their anchor after the pan",
    "lost_while_away_mean": "declared lost while out of view (per run)",
    "lost_at_end_rate": "taken object ends lost",
    "lost_after_s_mean": "lost after it was gone (s)",
    "track_ms_p50": "tracker ms per frame, median",
    "track_ms_p95": "tracker ms per frame, p95",
}


def summary_table(summaries: dict[str, dict[str, Any]]) -> str:
    """A markdown table of the aggregates, one column per mode."""
    modes = list(summaries)
    keys = [k for k in _LABELS if any(k in s for s in summaries.values())]
    lines = ["| | " + " | ".join(m.replace("_", " ") for m in modes) + " |"]
    lines.append("|---|" + "---:|" * len(modes))
    lines.append("| runs | " + " | ".join(str(summaries[m]["runs"]) for m in modes) + " |")
    for key in keys:
        cells = []
        for m in modes:
            v = summaries[m].get(key)
            if v is None:
                cells.append("—")
            elif key.endswith("_rate"):
                n = summaries[m].get(key[: -len("rate")] + "n", summaries[m]["runs"])
                cells.append(f"{v:.1%} ({round(v * n)}/{n})")
            elif isinstance(v, float):
                cells.append(f"{v:.3f}")
            else:
                cells.append(str(v))
        lines.append(f"| {_LABELS[key]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="anchor-scenario", description=__doc__.splitlines()[0])
    parser.add_argument("name", help="scenario name, or 'list'")
    parser.add_argument(
        "--split",
        type=Split,
        choices=list(Split),
        default=Split.TEST,
        help="which seeds and families (default: test; read tune while changing code)",
    )
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--seed", type=int, help="first seed (default: the split's first)")
    parser.add_argument("--json", action="store_true", help="print every number as JSON")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--no-tracker", action="store_true", help="anchor without the tracker")
    mode.add_argument("--compare", action="store_true", help="with and without, same frames")
    parser.add_argument("--swaps", type=int, help="shell game: this many swaps (default 5-20)")
    parser.add_argument("--jobs", type=int, default=1, help="processes rendering frames")
    parser.add_argument("--cache", type=Path, help="frame cache (default var/cache/scenarios)")
    parser.add_argument("--no-cache", action="store_true", help="render every run afresh")
    parser.add_argument("--plot", type=Path, help="plot beliefs and trajectories of run 0")
    parser.add_argument("--out", type=Path, help="also write the JSON here")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument(
        "--record",
        type=Path,
        help="write the runs' perceived frames as a recording (anchor-replay) instead of scoring",
    )
    parser.add_argument(
        "--view", action="store_true", help="tell the tracker the camera frustum every frame"
    )
    args = parser.parse_args(argv)

    if args.name == "list":
        for name in scenario_names():
            print(name)
        return 0
    if args.runs < 1:
        parser.error("--runs must be >= 1")
    try:
        args.seed = seeds(args.split, args.runs, args.seed).start
        check_family(args.split, args.name)
    except SplitError as exc:
        print(f"anchor-scenario: {exc}", file=sys.stderr)
        return 2
    modes = ["tracker", "no_tracker"] if args.compare else (
        ["no_tracker"] if args.no_tracker else ["tracker"]
    )  # fmt: skip
    cache = None
    if not args.no_cache:
        from anchoring.matching.experiment import default_cache_dir

        cache = args.cache or default_cache_dir()
    if args.record is not None:
        try:
            count = record_scenarios(
                args.name, args.record, runs=args.runs, seed=args.seed, swaps=args.swaps,
                cache=cache, progress=not args.quiet,
            )  # fmt: skip
        except (KeyError, ValueError) as exc:
            print(f"anchor-scenario: {exc.args[0] if exc.args else exc}", file=sys.stderr)
            return 2
        print(
            f"{args.record}: {count} frames of {args.runs} runs of {args.name} "
            f"({args.split} split, seeds {args.seed}-{args.seed + args.runs - 1})"
        )
        return 0
    try:
        results = run_scenarios(
            args.name,
            runs=args.runs,
            seed=args.seed,
            modes=modes,
            swaps=args.swaps,
            cache=cache,
            jobs=max(1, args.jobs),
            progress=not args.quiet,
            view=args.view,
        )
    except (KeyError, ValueError) as exc:
        print(f"anchor-scenario: {exc.args[0] if exc.args else exc}", file=sys.stderr)
        return 2
    summaries = {m: aggregate(r) for m, r in results.items()}
    doc = {
        "scenario": args.name,
        "split": str(args.split),
        "runs": args.runs,
        "seed": args.seed,
        "swaps": args.swaps,
        "view": args.view,
        "summary": summaries,
        "per_run": {m: [r.as_dict() for r in rs] for m, rs in results.items()},
    }
    if args.plot is not None:
        from anchoring.tracking.plots import plot_run

        first = {m: rs[0] for m, rs in results.items()}
        plot_run(make_scenario(args.name, args.seed, args.swaps), first, args.plot)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(doc, indent=1, default=str))
    if args.json:
        print(json.dumps(doc, indent=1, default=str))
    else:
        title = args.name + (f" ({args.swaps} swaps)" if args.swaps else "")
        print(f"{title}: {args.runs} runs of the {args.split} split from seed {args.seed}\n")
        print(summary_table(summaries))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

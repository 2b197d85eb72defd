"""Scenario runs with ground truth: anchoring (with or without the tracker) scored per run.

A run renders and perceives a scenario (or loads its perceived frames from the cache), then
anchors it frame by frame with :class:`~anchoring.management.AnchorManager` on a
:class:`~anchoring.management.MemorySpace`, exactly as the server would, with an
:class:`~anchoring.tracking.AnchorTracker` or without one. Scores:

* for every scenario: identity switches, IDF1, false acquisitions
  (:func:`~anchoring.matching.metrics.sequence_scores`), and *false losses*: an anchor
  declared lost while its object was still on the table;
* ``apple_hand``: whether the apple keeps its anchor after the hand let go (``kept``; its
  negation is the new apple anchor of the seed's Fig 5.4), and the tracked position's error
  just before it is seen again;
* ``shell_game``: whether the cup the tracker names for the ball (its best hypothesis) is
  the anchor of the cup that holds it, and the probability it gives that cup; without a
  tracker the answer is the cup nearest to where the ball was last seen; after the reveal,
  whether the ball keeps its anchor;
* ``leave_view``: the share of objects that keep their anchor after the camera comes back,
  and how many were declared lost while out of view;
* ``taken_away``: whether the object's anchor ends lost, and how long after it was gone.
"""

from __future__ import annotations

import asyncio
import math
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from anchoring.anchor_state import TrackingBelief
from anchoring.management import AnchorManager, MemorySpace
from anchoring.management.tracking import Tracker
from anchoring.matching.metrics import SequenceScores, sequence_scores
from anchoring.matching.model import MatchModel
from anchoring.model import AnchorState, Vec3
from anchoring.sim.scenarios.library import Scenario
from anchoring.sim.scenarios.runner import ScenarioFrame
from anchoring.sim.scenarios.unobserved import TrackingScenario


@dataclass(frozen=True, slots=True)
class AnchorSnapshot:
    """An anchor's state after a frame (for scores and plots)."""

    state: AnchorState
    position: Vec3
    tracking: TrackingBelief | None


@dataclass(frozen=True, slots=True, eq=False)
class FrameLog:
    """What anchoring made of one frame.

    Attributes:
        t: seconds since the start of the scenario.
        pairs: (object id, anchor symbol) of every percept.
        anchors: every anchor's state after the frame.
        truth: object id → true position (objects in the scene).
        lost: anchors declared lost in this frame.
        track_s: seconds the tracker took (0 without one).
    """

    t: float
    pairs: tuple[tuple[int, str], ...]
    anchors: dict[str, AnchorSnapshot]
    truth: dict[int, Vec3]
    lost: tuple[str, ...]
    track_s: float


@dataclass(frozen=True, slots=True, eq=False)
class RunResult:
    """One scored run."""

    scenario: str
    seed: int
    tracker: bool
    scores: SequenceScores
    checks: dict[str, Any]
    false_lost: int
    events: tuple[str, ...]
    log: tuple[FrameLog, ...] = field(repr=False, default=())

    def as_dict(self) -> dict[str, Any]:
        track = [f.track_s * 1000 for f in self.log]
        return {
            "scenario": self.scenario,
            "seed": self.seed,
            "tracker": self.tracker,
            **self.scores.as_dict(),
            "false_lost": self.false_lost,
            "checks": self.checks,
            "track_ms_max": max(track, default=0.0),
            "events": list(self.events),
        }


class _TimedTracker:
    """Wraps a tracker to time each call (the manager's timings include matching)."""

    def __init__(self, inner: Tracker) -> None:
        self.inner = inner
        self.last_s = 0.0

    def track(self, frame: Any) -> Any:
        import time

        start = time.perf_counter()
        out = self.inner.track(frame)
        self.last_s = time.perf_counter() - start
        return out


async def anchor_run(
    frames: Sequence[ScenarioFrame],
    *,
    tracker: Tracker | None,
    model: MatchModel | None = None,
) -> list[FrameLog]:
    """Anchor perceived frames in memory, one at a time; what happened in each frame."""
    timed = _TimedTracker(tracker) if tracker is not None else None
    space = MemorySpace()
    manager = AnchorManager(space, model, tracker=timed)
    start = frames[0].t if frames else 0.0
    logs = []
    try:
        for f in frames:
            if timed is not None:
                timed.last_s = 0.0
            report = await manager.process(f.percepts, f.t)
            pairs = tuple((oid, o.symbol) for oid, o in zip(f.labels, report.outcomes, strict=True))
            anchors = {
                a.symbol: AnchorSnapshot(a.state, a.position, a.tracking) for a in space.index
            }
            truth = {t.object_id: t.position for t in f.truth}
            logs.append(
                FrameLog(
                    f.t - start,
                    pairs,
                    anchors,
                    truth,
                    tuple(report.lost),
                    timed.last_s if timed is not None else 0.0,
                )
            )
    finally:
        manager.close()
    return logs


def _owners(logs: Sequence[FrameLog]) -> dict[str, int]:
    """Anchor symbol → the object whose percepts it got most."""
    counts: Counter[tuple[str, int]] = Counter()
    for f in logs:
        for oid, symbol in f.pairs:
            counts[(symbol, oid)] += 1
    best: dict[str, tuple[int, int]] = {}
    for (symbol, oid), n in counts.items():
        if oid > 0 and n > best.get(symbol, (0, 0))[1]:
            best[symbol] = (oid, n)
    return {s: oid for s, (oid, _) in best.items()}


def _symbols_of(
    logs: Sequence[FrameLog], oid: int, t0: float = -math.inf, t1: float = math.inf
) -> list[str]:
    return [s for f in logs if t0 <= f.t <= t1 for o, s in f.pairs if o == oid]


def _on_table(scenario: Scenario, p: Vec3) -> bool:
    table = scenario.sequence.table
    return (
        abs(p[0]) <= table.size[0] / 2 + 0.02
        and abs(p[1]) <= table.size[1] / 2 + 0.02
        and table.height - 0.05 <= p[2] <= table.height + 0.5
    )


def false_losses(scenario: Scenario, logs: Sequence[FrameLog]) -> int:
    """Anchors declared lost while their object stood on the table (and was not being
    perceived under another anchor: losing a duplicate is not a false loss)."""
    owners = _owners(logs)
    n = 0
    for f in logs:
        seen = {oid for oid, _ in f.pairs}
        for symbol in f.lost:
            oid = owners.get(symbol)
            p = f.truth.get(oid) if oid is not None else None
            if p is not None and oid not in seen and _on_table(scenario, p):
                n += 1
    return n


def _frame_at(logs: Sequence[FrameLog], t: float) -> FrameLog:
    """The last frame at or before ``t``."""
    best = logs[0]
    for f in logs:
        if f.t <= t + 1e-6:
            best = f
    return best


def _current_symbol(logs: Sequence[FrameLog], oid: int, t: float) -> str | None:
    """The anchor given to object ``oid``'s most recent percept at or before ``t``."""
    found = _symbols_of(logs, oid, t1=t + 1e-6)
    return found[-1] if found else None


def check_apple(sc: TrackingScenario, logs: Sequence[FrameLog]) -> dict[str, Any]:
    apple = sc.role("target")
    released = sc.marks["released"]
    before = _symbols_of(logs, apple, t1=sc.marks["hidden"])[-1:]
    after = _symbols_of(logs, apple, t0=released)
    out: dict[str, Any] = {"seen_after": bool(after), "kept": None, "new_anchor": None}
    if not before or not after:
        return out
    out["kept"] = after[-1] == before[0]
    out["new_anchor"] = after[-1] != before[0]
    out["apple_anchor"] = before[0]
    out["final_anchor"] = after[-1]
    # where the tracker had the apple just before it was seen again
    first_after = next(f for f in logs if f.t >= released and any(o == apple for o, _ in f.pairs))
    prior = [f for f in logs if f.t < first_after.t]
    if prior and before[0] in prior[-1].anchors and apple in prior[-1].truth:
        snap = prior[-1].anchors[before[0]]
        out["error_before_seen_m"] = math.dist(snap.position, prior[-1].truth[apple])
        out["state_before_seen"] = snap.state.value
    return out


def _hypothesis_p(tracking: TrackingBelief | None, symbol: str) -> float:
    if tracking is None:
        return 0.0
    return float(sum(h.p for h in tracking.hypotheses if h.of == symbol))


def check_shell(sc: TrackingScenario, logs: Sequence[FrameLog]) -> dict[str, Any]:
    ball = sc.role("ball")
    true_cup = sc.role("ball_cup")
    t_eval = sc.marks["eval"]
    frame = _frame_at(logs, t_eval)
    seen = _symbols_of(logs, ball, t1=sc.marks["hidden"])
    out: dict[str, Any] = {"cup_right": None, "p_true": None, "answer": None}
    if not seen:
        return out
    ball_symbol = seen[-1]
    cup_symbols = {c: _current_symbol(logs, c, t_eval) for c in sc.roles["cups"]}
    truth_symbol = cup_symbols.get(true_cup)
    snap = frame.anchors.get(ball_symbol)
    answer = None
    source = "none"
    if snap is not None and snap.tracking is not None and snap.tracking.hypotheses:
        top = snap.tracking.hypotheses[0]
        if top.of in cup_symbols.values():
            answer, source = top.of, "tracker"
    if answer is None and snap is not None:
        # no belief: the cup nearest to where the ball is thought to be
        cups = [
            (s, frame.anchors[s].position)
            for s in cup_symbols.values()
            if s in frame.anchors and s != ball_symbol
        ]
        if cups:
            answer = min(cups, key=lambda c: math.dist(c[1][:2], snap.position[:2]))[0]
            source = "nearest"
    out.update(
        cup_right=answer is not None and answer == truth_symbol,
        answer=answer,
        truth=truth_symbol,
        answer_source=source,
        p_true=_hypothesis_p(snap.tracking if snap else None, truth_symbol or ""),
        ball_state=snap.state.value if snap else None,
        cups_distinct=len({s for s in cup_symbols.values() if s}) == len(cup_symbols),
    )
    lifted = sc.role("lifted")
    after = _symbols_of(logs, ball, t0=sc.marks["reveal"])
    if lifted == true_cup:
        out["revealed"] = True
        out["reveal_kept"] = bool(after) and after[-1] == ball_symbol
    else:
        out["revealed"] = False
        end = logs[-1].anchors.get(ball_symbol)
        out["p_lifted_end"] = _hypothesis_p(
            end.tracking if end else None, cup_symbols.get(lifted) or ""
        )
    return out


def check_leave_view(sc: TrackingScenario, logs: Sequence[FrameLog]) -> dict[str, Any]:
    t_away, t_back = sc.marks["away"], sc.marks["back"]
    kept = total = lost_away = 0
    for oid in sc.roles["away"]:
        before = _symbols_of(logs, oid, t1=t_away)
        after = _symbols_of(logs, oid, t0=t_back)
        if not before or not after:
            continue
        total += 1
        kept += after[-1] == before[-1]
        lost_away += any(before[-1] in f.lost for f in logs if t_away <= f.t <= t_back)
    return {
        "objects": total,
        "kept": kept,
        "kept_rate": kept / total if total else None,
        "lost_while_away": lost_away,
    }


def check_taken(sc: TrackingScenario, logs: Sequence[FrameLog]) -> dict[str, Any]:
    target = sc.role("target")
    seen = _symbols_of(logs, target)
    if not seen:
        return {"lost_at_end": None}
    symbol = seen[-1]
    end = logs[-1].anchors.get(symbol)
    lost_t = next((f.t for f in logs if symbol in f.lost), None)
    return {
        "lost_at_end": end is not None and end.state is AnchorState.LOST,
        "end_state": end.state.value if end else None,
        "lost_after_s": None if lost_t is None else lost_t - sc.marks["gone"],
        "by_hand": "carrier" in sc.roles,
    }


CHECKS: dict[str, Callable[[TrackingScenario, Sequence[FrameLog]], dict[str, Any]]] = {
    "apple_hand": check_apple,
    "shell_game": check_shell,
    "leave_view": check_leave_view,
    "taken_away": check_taken,
}


def score_run(scenario: Scenario, logs: Sequence[FrameLog], *, tracker: bool) -> RunResult:
    """Score an anchored run against the scenario's ground truth."""
    scores = sequence_scores([list(f.pairs) for f in logs])
    checks: dict[str, Any] = {}
    if isinstance(scenario, TrackingScenario):
        family = "shell_game" if scenario.name.startswith("shell_game") else scenario.name
        check = CHECKS.get(family)
        if check is not None and logs:
            checks = check(scenario, logs)
    return RunResult(
        scenario.name,
        scenario.seed,
        tracker,
        scores,
        checks,
        false_losses(scenario, logs),
        scenario.events,
        tuple(logs),
    )


def run_once(
    scenario: Scenario,
    frames: Sequence[ScenarioFrame],
    *,
    tracker: Tracker | None,
    model: MatchModel | None = None,
) -> RunResult:
    """Anchor and score one run."""
    logs = asyncio.run(anchor_run(frames, tracker=tracker, model=model))
    return score_run(scenario, logs, tracker=tracker is not None)


def aggregate(results: Sequence[RunResult]) -> dict[str, Any]:
    """Totals and rates over runs: scores summed or averaged, checks as rates / means."""
    n = len(results)
    out: dict[str, Any] = {"runs": n}
    if not n:
        return out
    for key in ("id_switches", "false_acquisitions", "spurious", "objects", "anchors"):
        out[key] = sum(getattr(r.scores, key) for r in results)
    out["idf1"] = sum(r.scores.idf1 for r in results) / n
    out["false_lost"] = sum(r.false_lost for r in results)
    keys = dict.fromkeys(k for r in results for k in r.checks)
    for key in keys:
        values: list[float | bool] = [
            v for r in results if isinstance(v := r.checks.get(key), int | float)
        ]
        if not values:
            continue
        if all(isinstance(v, bool) for v in values):
            out[f"{key}_rate"] = sum(bool(v) for v in values) / len(values)
            out[f"{key}_n"] = len(values)
        else:
            out[f"{key}_mean"] = sum(float(v) for v in values) / len(values)
    times = sorted(f.track_s * 1000 for r in results for f in r.log)
    if times and times[-1] > 0:
        out["track_ms_p50"] = times[len(times) // 2]
        out["track_ms_p95"] = times[min(len(times) - 1, int(0.95 * len(times)))]
    return out


def cache_dir_for(scenario: Scenario, root: Path) -> Path:
    """Where a scenario's perceived frames are cached: tracking scenarios in a versioned
    folder (their builders change the frames), the others where ``anchor-eval`` keeps them."""
    from anchoring.sim.scenarios.unobserved import SCENARIO_VERSION

    if isinstance(scenario, TrackingScenario):
        return root / f"tracking-v{SCENARIO_VERSION}"
    return root

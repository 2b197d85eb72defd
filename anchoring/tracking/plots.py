"""Plots of tracked runs: beliefs over time and trajectories (for ``docs/tracking.md``)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from anchoring.sim.scenarios.library import Scenario
from anchoring.sim.scenarios.unobserved import TrackingScenario
from anchoring.tracking.belief import CONTACT
from anchoring.tracking.evaluate import FrameLog, RunResult, _owners

_CUP_COLORS = ("tab:blue", "tab:orange", "tab:green")


def _figure(rows: int, cols: int, size: tuple[float, float]) -> tuple[Any, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(rows, cols, figsize=size, squeeze=False)
    return fig, axes


def _track_of(logs: Sequence[FrameLog], oid: int) -> tuple[list[float], list[float], list[float]]:
    ts, xs, ys = [], [], []
    for f in logs:
        p = f.truth.get(oid)
        if p is not None and abs(p[0]) < 3:
            ts.append(f.t)
            xs.append(p[0])
            ys.append(p[1])
    return ts, xs, ys


def _anchor_track(
    logs: Sequence[FrameLog], symbol: str, states: tuple[str, ...]
) -> tuple[list[float], list[float]]:
    xs, ys = [], []
    for f in logs:
        a = f.anchors.get(symbol)
        if a is not None and a.state.value in states:
            xs.append(a.position[0])
            ys.append(a.position[1])
    return xs, ys


def plot_shell(sc: TrackingScenario, result: RunResult, path: Path) -> None:
    """Belief of the ball's cup over time (stacked, by true cup) and the trajectories."""
    logs = result.log
    owners = _owners(logs)
    ball = sc.role("ball")
    cups = sc.roles["cups"]
    symbols = [s for f in logs for o, s in f.pairs if o == ball]
    if not symbols:
        return
    ball_symbol = symbols[0]
    fig, axes = _figure(2, 1, (10, 7.5))
    ax = axes[0][0]
    ts = [f.t for f in logs]
    stacks: dict[Any, list[float]] = {c: [] for c in cups}
    stacks["free"] = []
    for f in logs:
        a = f.anchors.get(ball_symbol)
        hyps = a.tracking.hypotheses if a is not None and a.tracking is not None else ()
        row = dict.fromkeys(stacks, 0.0)
        for h in hyps:
            cup = owners.get(h.of)
            row[cup if cup in cups and h.relation in CONTACT else "free"] += h.p
        for k, values in stacks.items():
            values.append(row[k])
    colors = [*_CUP_COLORS[: len(cups)], "lightgray"]
    labels = [f"under cup #{c}" + (" (holds it)" if c == sc.role("ball_cup") else "") for c in cups]
    ax.stackplot(ts, *stacks.values(), labels=[*labels, "free (stays / behind)"], colors=colors)
    for event in sc.events:
        if event.startswith("swap") and "at t=" in event:
            t = float(event.split("at t=")[1].split("s")[0])
            ax.axvline(t, color="k", lw=0.5, alpha=0.4)
    for mark, style in (("hidden", "--"), ("eval", ":"), ("reveal", "-.")):
        if mark in sc.marks:
            ax.axvline(sc.marks[mark], color="k", ls=style, lw=1.0)
    ax.set_ylim(0, 1)
    ax.set_xlim(0, ts[-1])
    ax.set_ylabel("belief of the ball's cup")
    ax.set_title(
        f"shell game, seed {sc.seed}: {len([e for e in sc.events if e.startswith('swap')])}"
        " swaps (thin lines), ball hidden (--), scored (:), a cup lifted (-.)"
    )
    ax.legend(loc="lower left", fontsize=8)
    ax = axes[1][0]
    for c, color in zip(cups, _CUP_COLORS, strict=False):
        _, xs, ys = _track_of(logs, c)
        ax.plot(xs, ys, color=color, lw=1, alpha=0.5, label=f"cup #{c} (truth)")
    _, xs, ys = _track_of(logs, ball)
    ax.plot(xs, ys, color="k", lw=2.5, alpha=0.35, label="ball (truth)")
    xs, ys = _anchor_track(logs, ball_symbol, ("tracked",))
    ax.plot(xs, ys, ".", color="crimson", ms=3, label=f"{ball_symbol} tracked (best hypothesis)")
    xs, ys = _anchor_track(logs, ball_symbol, ("observed",))
    ax.plot(xs, ys, "o", color="crimson", mfc="none", ms=6, label=f"{ball_symbol} observed")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper right", fontsize=7, ncol=2)
    ax.set_title("trajectories on the table (camera at y = -0.95)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def plot_apple(sc: TrackingScenario, results: Mapping[str, RunResult], path: Path) -> None:
    """Trajectories of the apple and the hand, and the apple's anchors with and without
    the tracker; below, the tracked position's error over time."""
    apple, hand = sc.role("target"), sc.role("carrier")
    fig, axes = _figure(1, 2, (12, 4.8))
    ax = axes[0][0]
    any_log = next(iter(results.values())).log
    _, xs, ys = _track_of(any_log, hand)
    ax.plot(xs, ys, color="peru", lw=1, alpha=0.6, label="hand (truth)")
    _, xs, ys = _track_of(any_log, apple)
    ax.plot(xs, ys, color="k", lw=3, alpha=0.3, label="apple (truth)")
    markers = {"tracker": ("crimson", "with tracker"), "no_tracker": ("tab:blue", "no tracker")}
    for mode, result in results.items():
        color, label = markers[mode]
        seen = [s for f in result.log for o, s in f.pairs if o == apple]
        for k, symbol in enumerate(dict.fromkeys(seen)):
            xs, ys = _anchor_track(result.log, symbol, ("observed",))
            ax.plot(xs, ys, "o" if k == 0 else "s", color=color, mfc="none", ms=7 - 2 * k,
                    label=f"{symbol} observed ({label})")  # fmt: skip
            txs, tys = _anchor_track(result.log, symbol, ("tracked",))
            if txs:
                ax.plot(txs, tys, ".-", color=color, ms=3, lw=0.8, label=f"{symbol} tracked")
    _, axs, ays = _track_of(any_log, apple)
    if axs:
        ax.set_xlim(min(axs) - 0.15, max(axs) + 0.15)
        ax.set_ylim(min(ays) - 0.15, max(ays) + 0.15)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=7, loc="best")
    ax.set_title(f"apple moved by a hand (seed {sc.seed}); the hand's path in tan")
    ax = axes[0][1]
    for mode, result in results.items():
        color, label = markers[mode]
        seen = [s for f in result.log for o, s in f.pairs if o == apple]
        if not seen:
            continue
        first = seen[0]
        ts, err = [], []
        for f in result.log:
            a, p = f.anchors.get(first), f.truth.get(apple)
            if a is not None and p is not None:
                ts.append(f.t)
                err.append(math.dist(a.position, p))
        ax.plot(ts, err, color=color, label=f"{first}: anchor position - truth ({label})")
    for key, style in (("hidden", "--"), ("released", ":")):
        ax.axvline(sc.marks[key], color="k", ls=style, lw=1)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("error (m)")
    ax.set_title("cupped (--) and let go (:)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def plot_states(sc: Scenario, result: RunResult, path: Path) -> None:
    """Each anchor's state over time (observed, tracked, lost)."""
    logs = result.log
    owners = _owners(logs)
    symbols = sorted({s for f in logs for s in f.anchors}, key=lambda s: (owners.get(s, 99), s))
    fig, axes = _figure(1, 1, (10, 0.35 * len(symbols) + 1.5))
    ax = axes[0][0]
    colors = {"observed": "tab:green", "tracked": "tab:orange", "lost": "tab:red"}
    dt = logs[1].t - logs[0].t if len(logs) > 1 else 0.1
    for row, symbol in enumerate(symbols):
        for f in logs:
            a = f.anchors.get(symbol)
            if a is not None:
                ax.barh(row, dt, left=f.t, color=colors[a.state.value], height=0.7, lw=0)
    ax.set_yticks(range(len(symbols)), [f"{s} (#{owners.get(s, '-')})" for s in symbols])
    ax.set_xlabel("t (s)")
    ax.set_title(f"{sc.name}, seed {sc.seed}: observed (green), tracked (orange), lost (red)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def plot_run(sc: Scenario, results: Mapping[str, RunResult], path: Path) -> None:
    """The plot that fits the scenario (run 0 of each mode)."""
    tracked = results.get("tracker") or next(iter(results.values()))
    if isinstance(sc, TrackingScenario) and sc.name.startswith("shell_game"):
        plot_shell(sc, tracked, path)
    elif isinstance(sc, TrackingScenario) and sc.name == "apple_hand":
        plot_apple(sc, results, path)
    else:
        plot_states(sc, tracked, path)

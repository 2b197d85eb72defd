"""Matching benchmark: 20 percepts a frame against 1k … 1M anchors (issue 6, item 7).

``python -m bench.matching [--sizes 1000,10000,100000,1000000] [--repeats 3] [--quick]``

**Anchor spaces.** A simulated grocery space (``anchoring.sim.grocery.generate_anchors``) is
laid out the way a large deployment is: the 6,830-anchor kitchen of §6.3 (the catalogue's
fridge, shelves, cupboards... and a bathroom shelf) is one *house*; a space of ``n`` anchors
is ``ceil(n / 6830)`` houses, 10 m apart on a square grid (a street, or a warehouse of
kitchen-sized blocks), each anchor in a random house at its generated place. The density
per place is then the kitchen's at every size. (``--dense`` keeps every anchor in one
kitchen, as the generator does: a million anchors about 1 cm apart, which no robot meets.)

**Frames** of 20 percepts, perceived 0.1 s apart:

* *warm* (a robot at work): the robot looks at one place — 15 anchors within 0.5 m of a
  random anchor are re-observed (1 cm position noise, jittered colour histogram and f-sum,
  CNN-like hypotheses with a wrong top class 27% of the time) and 5 new objects stand
  there — for ``--frames-per-visit`` frames, then moves on. Every frame goes through
  ``AnchorManager.process`` on a ``MemorySpace``: re-acquisitions update their anchors, the
  new objects are acquired and then re-acquired, one batched write a frame, the match
  index following the store's listener;
* *cold*: 15 random anchors anywhere and 5 new objects at random places, every frame, on the
  unchanged space (nothing is written): no cache helps;
* *brute force* (the baseline, same run, on the cold frames): the similarity vectors of
  every percept against every anchor (numpy over anchor arrays stacked once, in chunks),
  the same model, the same assignment.

Timed per frame: ``FrameMatcher.match`` (pre-filter, similarity vectors, model, Hungarian
assignment: wall and CPU time) and, for warm frames, the whole ``AnchorManager.process``.
Accuracy: a re-observed percept must re-acquire its anchor; a new object must be acquired
at its first sighting and re-acquired by that anchor afterwards. Memory: resident-set growth
while the anchors, the store index and the match index are built, and the match index's
own arrays. Results go to ``var/bench/matching.{md,json}`` and the ``matching`` section of
``docs/benchmarks.md`` (``--no-write`` to skip).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import platform
import resource
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree
from tqdm import tqdm

from anchoring.management import AnchorManager, MemorySpace
from anchoring.matching.features import AttributeBlock, unit_histograms
from anchoring.matching.model import MatchModel, load_default_model, load_model
from anchoring.matching.similarity import TIME_SCALE_S
from anchoring.model import Anchor
from anchoring.sim.grocery import generate_anchors
from anchoring.sim.grocery_frames import (
    PERCEPTS,
    Frame,
    NewObjects,
    cold_frames,
    run_warm,
    spread,
    warm_frames,
)
from anchoring.store.embedded import var_dir
from bench.report import write_section

BRUTE_CHUNK = 200_000


def rss_mb() -> float:
    with open("/proc/self/statm") as fh:
        pages = int(fh.read().split()[1])
    return pages * resource.getpagesize() / 2**20


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f} {five:.2f} {fifteen:.2f}"


# -- the baseline ----------------------------------------------------------------------------


class BruteForce:
    """Every percept against every anchor: stacked attribute arrays, chunked numpy."""

    def __init__(self, anchors: Sequence[Anchor], model: MatchModel) -> None:
        self.model = model
        self.symbols = [a.symbol for a in anchors]
        n = len(anchors)
        self.positions = np.array([a.position for a in anchors], dtype=np.float64)
        self.extents = np.array([a.extent for a in anchors], dtype=np.float64)
        hist = np.empty((n, 256), np.float32)
        fsum = np.empty((n, 256), np.float32)
        for i, a in enumerate(anchors):
            hist[i] = a.color_histogram.reshape(-1) if a.color_histogram is not None else 1 / 256
            fsum[i] = a.fsum.reshape(-1) if a.fsum is not None else 0.0
        self.hist_unit, self.hist_flat = unit_histograms(hist)
        self.fsum = fsum
        self.times = np.array([a.last_seen for a in anchors])
        names = sorted({a.category for a in anchors})
        self.class_id = {c: i for i, c in enumerate(names)}
        self.top = np.array([self.class_id[a.category] for a in anchors])
        self.top_p = np.array([a.class_probability for a in anchors])

    @property
    def nbytes(self) -> int:
        arrays = (self.positions, self.extents, self.hist_unit, self.fsum, self.times, self.top,
                  self.top_p)  # fmt: skip
        return sum(int(a.nbytes) for a in arrays)

    def match(self, frame: Frame) -> list[str | None]:
        block = AttributeBlock.from_percepts(frame.percepts, frame.t)
        rows, cols, scores = [], [], []
        for i in range(len(frame.percepts)):
            classes = block.classes[i]
            lookup = np.zeros(len(self.class_id) + 1)
            for c, p in classes.items():
                if c in self.class_id:
                    lookup[self.class_id[c]] = p
            p_top_id = self.class_id.get(block.top[i], len(self.class_id))
            for start in range(0, len(self.symbols), BRUTE_CHUNK):
                sl = slice(start, start + BRUTE_CHUNK)
                X = np.empty((len(self.top[sl]), 6))
                # Eq 4.1 on one-class anchors (the grocery space): the anchor's class in the
                # percept's hypotheses, and the percept's top class among the anchor's
                p, q = lookup[self.top[sl]], self.top_p[sl]
                p2 = np.full(len(q), classes.get(block.top[i], 0.0))
                q2 = np.where(self.top[sl] == p_top_id, q, 0.0)

                def term(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
                    ok = (a > 0) & (b > 0)
                    with np.errstate(divide="ignore", invalid="ignore"):
                        v = np.exp(-np.abs(a - b) / np.where(ok, a * b, 1.0))
                    return np.where(ok, v, 0.0)

                X[:, 0] = np.maximum(term(p, q), term(p2, q2))
                r = self.hist_unit[sl] @ block.hist_unit[i]
                r = np.where(self.hist_flat[sl] & block.hist_flat[i], 1.0, r)
                X[:, 1] = np.clip((1 + r) / 2, 0, 1)
                d = self.positions[sl] - block.positions[i]
                X[:, 2] = np.exp(-np.sqrt(np.einsum("ij,ij->i", d, d)))
                lo = np.minimum(self.extents[sl], block.extents[i]).sum(axis=1)
                hi = np.maximum(self.extents[sl], block.extents[i]).sum(axis=1)
                X[:, 3] = np.where(hi > 0, lo / np.where(hi > 0, hi, 1), 0)
                k = np.minimum(np.abs(frame.t - self.times[sl]) / TIME_SCALE_S, 700)
                X[:, 4] = 2 / (1 + np.exp(k))
                X[:, 5] = 1 - np.abs(self.fsum[sl] - block.fsums[i]).mean(axis=1)
                s = self.model.decision_function(X)
                ok = np.flatnonzero(s > 0)
                rows.extend([i] * len(ok))
                cols.extend((ok + start).tolist())
                scores.extend(s[ok].tolist())
        out: list[str | None] = [None] * len(frame.percepts)
        if rows:
            uc = sorted(set(cols))
            ci = {c: j for j, c in enumerate(uc)}
            cost = np.zeros((len(frame.percepts), len(uc)))
            for r_, c_, s_ in zip(rows, cols, scores, strict=True):
                cost[r_, ci[c_]] = -max(s_, 1e-9)
            ri, cj = linear_sum_assignment(cost)
            for r_, c_ in zip(ri, cj, strict=True):
                if cost[r_, c_] < 0:
                    out[r_] = self.symbols[uc[c_]]
        return out


def accuracy(frames: Sequence[Frame], results: Sequence[Sequence[str | None]]) -> float:
    """Static-space accuracy: re-observations re-acquire their anchor, new objects acquire."""
    right = total = 0
    for f, res in zip(frames, results, strict=True):
        for src, got in zip(f.sources, res, strict=True):
            right += src == got
            total += 1
    return right / max(total, 1)


# -- runs ------------------------------------------------------------------------------------


def _ms(values: Sequence[float], q: float = 50) -> float:
    return 1000.0 * float(np.percentile(values, q)) if values else float("nan")


def run_cold(manager: AnchorManager, frames: Sequence[Frame]) -> dict[str, Any]:
    matcher = manager.matcher
    wall, cpu, pairs, results = [], [], [], []
    for f in frames:
        t, c = time.perf_counter(), time.thread_time()
        out = matcher.match(f.percepts, f.t, f.colors, f.sizes)
        wall.append(time.perf_counter() - t)
        cpu.append(time.thread_time() - c)
        pairs.append(matcher.last_stats.pairs)
        results.append([a.symbol for a in out])
    return {"wall": wall, "cpu": cpu, "pairs": pairs, "accuracy": accuracy(frames, results)}


def _median_of_p50(repeats: Sequence[Sequence[float]]) -> float:
    return float(np.median([_ms(r) for r in repeats]))


def measure(
    n: int, args: argparse.Namespace, models: dict[str, MatchModel], seed: int
) -> list[dict[str, Any]]:
    """One row per model, on the same anchors and the same frames."""
    base = rss_mb()
    start = time.perf_counter()
    with tqdm(total=n, desc=f"generating {n:,} anchors", unit="anchor", leave=False) as bar:
        anchors = generate_anchors(n, seed=seed, progress=lambda k: bar.update(k - bar.n))
    houses = 1
    if not args.dense:
        anchors, houses = spread(anchors, seed)
    gen_s = time.perf_counter() - start
    after_gen = rss_mb()
    rows = []
    for name, model in models.items():
        row = _measure_model(anchors, args, model, seed, base=base, after_gen=after_gen)
        rows.append({"model": name, "houses": houses, "generate_s": gen_s, **row})
    return rows


def _measure_model(
    anchors: Sequence[Anchor],
    args: argparse.Namespace,
    model: MatchModel,
    seed: int,
    *,
    base: float,
    after_gen: float,
) -> dict[str, Any]:
    n = len(anchors)
    load_before = load()
    space = MemorySpace()
    start = time.perf_counter()
    space.load(anchors)
    put_s = time.perf_counter() - start
    after_index = rss_mb()
    start = time.perf_counter()
    manager = AnchorManager(space, model)
    rebuild_s = time.perf_counter() - start
    after_match = rss_mb()
    t0 = max(a.last_seen for a in anchors) + 3600.0
    new = NewObjects(anchors, seed)
    row: dict[str, Any] = {
        "anchors": n,
        "put_many_s": put_s,
        "match_index_build_s": rebuild_s,
        "rss_anchors_mb": after_gen - base,
        "rss_anchor_index_mb": after_index - after_gen,
        "rss_match_index_mb": after_match - after_index,
        "match_index_arrays_mb": manager.index.nbytes() / 2**20,
    }
    # cold frames on the unchanged space, and the brute force on the same frames
    cold = []
    cold_frames_all: list[Frame] = []
    for r in range(args.repeats):
        rng = np.random.default_rng([seed, n, r, 1])
        frames = cold_frames(anchors, new, args.cold_frames + 3, rng, t0)
        run_cold(manager, frames[:3])  # warm the interpreter, not the caches
        cold.append(run_cold(manager, frames[3:]))
        cold_frames_all.extend(frames[3:])
    row.update(
        {
            "cold_ms_p50": _median_of_p50([c["wall"] for c in cold]),
            "cold_ms_p95": _ms([w for c in cold for w in c["wall"]], 95),
            "cold_cpu_ms_p50": _median_of_p50([c["cpu"] for c in cold]),
            "cold_pairs": float(np.mean([p for c in cold for p in c["pairs"]])),
            "cold_accuracy": float(np.mean([c["accuracy"] for c in cold])),
            "cold_frames": sum(len(c["wall"]) for c in cold),
        }
    )
    if n <= args.brute_max:
        brute = BruteForce(anchors, model)
        k = max(3, min(len(cold_frames_all), args.brute_frames if n >= 100_000 else 20))
        bf_frames = cold_frames_all[:: max(1, len(cold_frames_all) // k)][:k]
        bt, br = [], []
        for f in tqdm(bf_frames, desc=f"brute force {n:,}", leave=False):
            t = time.perf_counter()
            br.append(brute.match(f))
            bt.append(time.perf_counter() - t)
        row.update(
            {
                "brute_ms_p50": _ms(bt),
                "brute_frames": len(bf_frames),
                "brute_accuracy": accuracy(bf_frames, br),
                "brute_arrays_mb": brute.nbytes / 2**20,
            }
        )
        del brute
    # warm frames: visits, written back through the manager
    positions = np.array([a.position for a in anchors])
    tree = cKDTree(positions)
    warm = []
    for r in range(args.repeats):
        rng = np.random.default_rng([seed, n, r, 2])
        frames = warm_frames(anchors, new, tree, rng, t0 + 600.0 * (r + 1), visits=args.visits,
                             per_visit=args.frames_per_visit)  # fmt: skip
        warm.append(asyncio.run(run_warm(manager, frames)))
    row.update(
        {
            "warm_ms_p50": _median_of_p50([w["wall"] for w in warm]),
            "warm_ms_p95": _ms([x for w in warm for x in w["wall"]], 95),
            "warm_cpu_ms_p50": _median_of_p50([w["cpu"] for w in warm]),
            "warm_frame_ms_p50": _median_of_p50([w["frame_wall"] for w in warm]),
            "warm_pairs": float(np.mean([p for w in warm for p in w["pairs"]])),
            "warm_accuracy": float(np.mean([w["accuracy"] for w in warm])),
            "warm_reobserved_accuracy": float(np.mean([w["reobserved_accuracy"] for w in warm])),
            "warm_new_acquired": float(np.mean([w["new_acquired"] for w in warm])),
            "warm_new_followed": float(np.mean([w["new_followed"] for w in warm])),
            "warm_frames": sum(len(w["wall"]) for w in warm),
            "cached_rows": manager.index.row_cache.used,
            "rss_after_mb": rss_mb() - base,
            "load_before": load_before,
            "load_after": load(),
        }
    )
    if "brute_ms_p50" in row:
        row["ratio_cold"] = row["brute_ms_p50"] / row["cold_ms_p50"]
        row["ratio_warm"] = row["brute_ms_p50"] / row["warm_ms_p50"]
    manager.close()
    return row


def load_models(spec: str) -> dict[str, MatchModel]:
    """``shipped`` and/or model files, comma-separated, by name (the file's classifier)."""
    out: dict[str, MatchModel] = {}
    for item in spec.split(","):
        model = load_default_model() if item == "shipped" else load_model(item)
        label = model.name + (" (shipped)" if item == "shipped" else f" ({Path(item).name})")
        out[label] = model
    return out


def run(sizes: Sequence[int], args: argparse.Namespace) -> dict[str, Any]:
    models = load_models(args.models)
    rows = []
    for n in sizes:
        for row in measure(n, args, models, args.seed):
            rows.append(row)
            print(json.dumps(row), file=sys.stderr)
    return {
        "machine": f"{platform.machine()}, {platform.python_implementation()} "
        f"{platform.python_version()}, numpy {np.__version__}",
        "model": ", ".join(models),
        "percepts_per_frame": PERCEPTS,
        "layout": "one kitchen (dense)" if args.dense else "houses of the grocery layout",
        "rows": rows,
    }


def markdown(result: dict[str, Any], command: str) -> str:
    rows = result["rows"]
    lines = [
        f"{result['machine']}; model `{result['model']}`; {result['percepts_per_frame']} "
        f"percepts a frame (15 re-observed, 5 new); layout: {result['layout']}. "
        "Matching = `FrameMatcher.match` (pre-filter, similarity vectors, model, assignment); "
        "frame = the whole `AnchorManager.process` (with the state updates and the batched "
        "write). p50: median over the repeats of each repeat's median; p95 over all frames.",
        "",
        "**Time per frame** (ms; ratio = brute force p50 / indexed p50)",
        "",
        "| anchors | model | houses | warm p50 | warm p95 | warm CPU p50 | frame p50 | cold p50 "
        "| cold p95 | cold CPU p50 | brute force p50 | ratio cold | ratio warm |",
        "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]  # fmt: skip
    for r in rows:
        brute = (
            f"{r['brute_ms_p50']:,.0f} | {r['ratio_cold']:,.0f}x | {r['ratio_warm']:,.0f}x"
            if "brute_ms_p50" in r
            else "— | — | —"
        )
        lines.append(
            f"| {r['anchors']:,} | {r['model']} | {r['houses']} | **{r['warm_ms_p50']:.2f}** | "
            f"{r['warm_ms_p95']:.2f} | {r['warm_cpu_ms_p50']:.2f} | {r['warm_frame_ms_p50']:.2f} | "
            f"{r['cold_ms_p50']:.2f} | {r['cold_ms_p95']:.2f} | {r['cold_cpu_ms_p50']:.2f} | "
            f"{brute} |"
        )
    lines += [
        "",
        "**Pairs and accuracy** (warm: re-observations re-acquire their anchor; new objects "
        "are acquired at their first sighting, then followed by that anchor)",
        "",
        "| anchors | model | warm pairs | re-observed | new acquired | new followed | warm all "
        "| cold pairs | cold acc. | brute force acc. |",
        "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]  # fmt: skip
    for r in rows:
        brute = f"{r['brute_accuracy']:.3f}" if "brute_accuracy" in r else "—"
        lines.append(
            f"| {r['anchors']:,} | {r['model']} | {r['warm_pairs']:.0f} | "
            f"{r['warm_reobserved_accuracy']:.3f} | "
            f"{r['warm_new_acquired']:.3f} | {r['warm_new_followed']:.3f} | "
            f"{r['warm_accuracy']:.3f} | {r['cold_pairs']:.0f} | {r['cold_accuracy']:.3f} | "
            f"{brute} |"
        )
    lines += [
        "",
        "**Memory and build** (resident-set growth, MB; build seconds)",
        "",
        "| anchors | model | anchor objects | store index | match index | match index arrays "
        "| rows cached | brute force arrays | generate + spread s | store index s | match index s "
        "| load (1, 5, 15 min) before → after |",
        "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]  # fmt: skip
    for r in rows:
        brute = f"{r['brute_arrays_mb']:,.0f}" if "brute_arrays_mb" in r else "—"
        lines.append(
            f"| {r['anchors']:,} | {r['model']} | {r['rss_anchors_mb']:,.0f} | "
            f"{r['rss_anchor_index_mb']:,.0f} | "
            f"{r['rss_match_index_mb']:,.0f} | {r['match_index_arrays_mb']:,.0f} | "
            f"{r['cached_rows']:,} | {brute} | {r['generate_s']:.1f} | {r['put_many_s']:.1f} | "
            f"{r['match_index_build_s']:.1f} | {r['load_before']} → {r['load_after']} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m bench.matching", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--sizes", default="1000,10000,100000,1000000")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--visits", type=int, default=20, help="places visited per repeat")
    parser.add_argument("--frames-per-visit", type=int, default=10)
    parser.add_argument("--cold-frames", type=int, default=50, help="cold frames per repeat")
    parser.add_argument("--brute-max", type=int, default=100_000,
                        help="largest space the brute-force baseline runs on")  # fmt: skip
    parser.add_argument("--brute-frames", type=int, default=10,
                        help="brute-force frames from 100k anchors on")  # fmt: skip
    parser.add_argument("--dense", action="store_true", help="every anchor in one kitchen")
    # the grocery generator's seeds split like the scenarios': 5,000 is the model's scale
    # check (anchor-eval train), reports come from 10,000 on
    parser.add_argument("--seed", type=int, default=10_000)
    parser.add_argument(
        "--models",
        default="shipped",
        help="'shipped' and/or match model files, comma-separated: each measured on the same "
        "anchors and frames in this run",
    )
    parser.add_argument("--quick", action="store_true",
                        help="1k and 10k anchors, 1 repeat, 5 visits, 10 cold frames")  # fmt: skip
    parser.add_argument("--no-write", action="store_true", help="leave docs/benchmarks.md alone")
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    if args.quick:
        sizes = [s for s in sizes if s <= 10_000]
        args.repeats, args.visits, args.cold_frames = 1, 5, 10
    result = run(sizes, args)
    command = "python -m bench.matching " + " ".join(argv if argv is not None else sys.argv[1:])
    text = markdown(result, command.strip())
    out = var_dir() / "bench"
    out.mkdir(parents=True, exist_ok=True)
    (out / "matching.json").write_text(json.dumps(result, indent=2))
    (out / "matching.md").write_text(text)
    print(text)
    if not args.no_write and not args.quick:
        write_section("matching", "Matching (issue 6)", command.strip(), text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

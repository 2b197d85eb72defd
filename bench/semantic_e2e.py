"""``/semantic/request`` end to end over the WebSocket: first use right after the server
reports healthy, then warm, against a bare FastAPI endpoint in the same run (issue 12).

    python -m bench.semantic_e2e                          # 6830 and 1,000,000 anchors
    python -m bench.semantic_e2e --sizes 6830 --repeat 3

Per size, a new ``anchor-server`` process (:func:`bench.servers.anchor_server`, the seeded
grocery space; its database is kept under ``var/bench/`` between runs, the server is
always started afresh and never warmed up) and, in order:

1. **healthy**: ``GET /health`` answers 200 (the clock starts there; the start time is
   reported);
2. **first use, 1 client**: ``--cold`` distinct requests (:mod:`bench.semantic_mix`:
   WordNet nouns, verbs and pairs, limits 1, 3, 10, 40), each asked once, one at a time;
3. **first use, N clients**: ``--clients`` clients for ``--duration`` s, every call a word
   never asked before (a mix of ``--cold-mix`` requests, interleaved over the clients);
4. **warm, 1 client** and **warm, N clients**: a mix of ``--warm-mix`` distinct requests,
   asked once beforehand, cycled; runs alternate with the bare endpoint (a FastAPI
   WebSocket answering a fixed reply of the median reply size, same uvicorn settings)
   and the medians of ``--repeat`` runs are reported.

Targets: first use p99 < 20 ms; warm p99 < 5 ms; warm with 10 clients ≥ 50% of the bare
endpoint's calls/s and p99 < 10 ms. Every row comes from this run.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import orjson
from tqdm import tqdm

from bench.report import table, write_section
from bench.semantic_mix import mix_request, percentile, share_mix, wordnet_mix
from bench.servers import anchor_server
from bench.wsload import LoadResult, median_result, run_load, start_server


def sequential(url: str, mix: Sequence[Mapping[str, Any]], label: str) -> list[float]:
    """Milliseconds of each call, one at a time over one connection.

    Raises:
        RuntimeError: a call failed (``result`` not true).
    """
    from websockets.sync.client import connect

    times = []
    with connect(url, compression=None, max_size=None) as ws:
        for n, args in enumerate(tqdm(mix, desc=label, unit="call", leave=False)):
            frame = orjson.dumps(
                {"op": "call_service", "id": f"s{n}", "service": "/semantic/request",
                 "args": args}
            ).decode()  # fmt: skip
            start = time.perf_counter()
            ws.send(frame)
            reply = str(ws.recv(timeout=60))
            times.append((time.perf_counter() - start) * 1000)
            if '"result":true' not in reply:
                raise RuntimeError(f"/semantic/request {args} failed: {reply[:300]}")
    return times


def _row(label: str, clients: int, calls_s: float | None, ms: Sequence[float] | LoadResult,
         bare: float | None) -> list[object]:  # fmt: skip
    if isinstance(ms, LoadResult):
        p50, p99, n = ms.p50_ms, ms.p99_ms, ms.calls
    else:
        p50, p99, n = statistics.median(ms), percentile(ms, 99), len(ms)
    rate = "" if calls_s is None else f"{calls_s:,.0f}"
    share = "" if calls_s is None or bare is None else f"{calls_s / bare:.0%}"
    return [label, clients, n, rate, share, f"{p50:.2f}", f"{p99:.2f}"]


def measure(size: int, args: argparse.Namespace, work: Path) -> tuple[list[list[object]], str]:
    cold_one = wordnet_mix(args.cold, seed=args.seed)
    cold_many = wordnet_mix(args.cold_mix, seed=args.seed + 1)
    warm = wordnet_mix(args.warm_mix, seed=args.seed + 2)
    started = time.perf_counter()
    with anchor_server(anchors=size, warm_up=False) as server:
        healthy_s = time.perf_counter() - started
        rows: list[list[object]] = []
        first = sequential(server.url, cold_one, "first use, 1 client")
        share_mix(cold_many, work / "cold.json")
        many = run_load(server.url, mix_request, clients=args.clients, duration=args.duration,
                        server_pid=server.pid)  # fmt: skip
        # Warm mix: every request once, then sized replies for the bare endpoint.
        sequential(server.url, warm, "warming the warm mix")
        share_mix(warm, work / "warm.json")
        from websockets.sync.client import connect

        sizes = []
        with connect(server.url, max_size=None) as ws:
            for n in range(0, len(warm), max(1, len(warm) // 50)):
                ws.send(orjson.dumps(mix_request(0, n)).decode())
                sizes.append(len(str(ws.recv(timeout=60))))
        reply_size = int(statistics.median(sizes))
        runs: dict[str, list[LoadResult]] = {"bare": [], "warm": [], "bare1": [], "warm1": []}
        with start_server("bare", reply_size=reply_size) as bare:
            for _ in tqdm(range(args.repeat), desc=f"{size:,} anchors: bare + warm", unit="set"):
                for key, url, pid, clients in (
                    ("bare", bare.url, bare.process.pid, args.clients),
                    ("warm", server.url, server.pid, args.clients),
                    ("bare1", bare.url, bare.process.pid, 1),
                    ("warm1", server.url, server.pid, 1),
                ):
                    request = None if key.startswith("bare") else mix_request
                    kwargs: dict[str, Any] = {"clients": clients, "duration": args.duration,
                                              "server_pid": pid}  # fmt: skip
                    if request is not None:
                        kwargs["request"] = request
                    runs[key].append(run_load(url, **kwargs))
    bare_n, warm_n = median_result(runs["bare"]), median_result(runs["warm"])
    bare_1, warm_1 = median_result(runs["bare1"]), median_result(runs["warm1"])
    rows.append(_row("first use, one at a time", 1, None, first, None))
    rows.append(_row("first use, every call a new word", args.clients, many.calls_per_s, many,
                     bare_n.calls_per_s))  # fmt: skip
    rows.append(_row("bare FastAPI endpoint", 1, bare_1.calls_per_s, bare_1, bare_1.calls_per_s))
    rows.append(_row("warm", 1, warm_1.calls_per_s, warm_1, bare_1.calls_per_s))
    rows.append(_row("bare FastAPI endpoint", args.clients, bare_n.calls_per_s, bare_n,
                     bare_n.calls_per_s))  # fmt: skip
    rows.append(_row("warm", args.clients, warm_n.calls_per_s, warm_n, bare_n.calls_per_s))
    ratio = warm_n.calls_per_s / bare_n.calls_per_s
    checks = [
        ("first use p99 < 20 ms", percentile(first, 99) < 20.0, f"{percentile(first, 99):.2f} ms"),
        ("warm p99 < 5 ms (1 client)", warm_1.p99_ms < 5.0, f"{warm_1.p99_ms:.2f} ms"),
        (f"warm, {args.clients} clients: ≥ 50% of bare", ratio >= 0.5, f"{ratio:.0%}"),
        (f"warm, {args.clients} clients: p99 < 10 ms", warm_n.p99_ms < 10.0,
         f"{warm_n.p99_ms:.2f} ms"),
    ]  # fmt: skip
    errors = many.errors + warm_n.errors + warm_1.errors
    verdict = (
        f"{size:,} anchors: healthy {healthy_s:.0f} s after start; median reply {reply_size} "
        f"bytes; errors {errors}. "
        + "; ".join(f"{name}: {'met' if ok else 'NOT met'} ({got})" for name, ok, got in checks)
        + "."
    )
    return [[f"{size:,}", *r] for r in rows], verdict


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="6830,1000000")
    parser.add_argument("--clients", type=int, default=10)
    parser.add_argument("--duration", type=float, default=4.0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cold", type=int, default=1500, help="first uses, one client")
    parser.add_argument("--cold-mix", type=int, default=30000, help="distinct, N clients")
    parser.add_argument("--warm-mix", type=int, default=1200, help="distinct, cycled")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-write", action="store_true")
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    rows: list[list[object]] = []
    verdicts = []
    with tempfile.TemporaryDirectory(prefix="bench-semantic-e2e-") as tmp:
        for size in sizes:
            size_rows, verdict = measure(size, args, Path(tmp))
            rows.extend(size_rows)
            verdicts.append(verdict)
    body = table(
        ["anchors", "run", "clients", "calls", "calls/s", "of bare", "p50 ms", "p99 ms"], rows
    )
    body += (
        f"\n\nFirst use: {args.cold:,} distinct requests one at a time right after /health "
        f"answered 200, then {args.clients} clients for {args.duration:g} s over "
        f"{args.cold_mix:,} more (no call repeats a word). Warm: {args.warm_mix:,} distinct "
        f"requests asked once, then cycled; medians of {args.repeat} runs alternating with "
        "the bare endpoint (fixed reply of the median reply size). Words drawn from all "
        "WordNet noun and verb lemmas (bench/semantic_mix.py, seed "
        f"{args.seed}); limits 1, 3, 10, 40. The load generator, the servers and FerretDB "
        "share the machine's cores.\n\n" + "\n\n".join(verdicts)
    )
    print(body)
    if not args.no_write:
        write_section(
            "semantic_e2e",
            "`/semantic/request` end to end over the WebSocket",
            f"python -m bench.semantic_e2e --sizes {args.sizes} --repeat {args.repeat} "
            f"--duration {args.duration:g}",
            body,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

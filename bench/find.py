"""``/anchoring/find`` over the WebSocket against the bare FastAPI ceiling (issue 12 point 5).

    python -m bench.find                               # 6830 anchors
    python -m bench.find --anchors 100000 --repeat 5
    python -m bench.find --anchors 1000000 --clients 10

One run per anchor-space size, written to its own section of ``docs/benchmarks.md``:

1. **first use**: right after the server reported ready (WordNet loaded, nothing asked of
   find yet), 10 clients send calls that no one asked before (``first_use_request``);
   then a bare endpoint in a fresh process gets the same load;
2. **warm**: runs alternate bare / find / find while a writer adds anchors over REST
   (``--write-rate`` a second), each repeated ``--repeat`` times; medians are reported.

The queries are the varied mix of :mod:`bench.find_mix` (40,000 distinct calls: classes,
colours, sizes, locations, limits, offsets, some ``counts_by``), so the server's result
cache cannot hold them. The bare endpoint is a FastAPI WebSocket that answers every call
with a fixed reply of the median size of the find replies, served by the same uvicorn
settings. Target at 10 clients: ≥ 60% of the bare endpoint's calls/s and p99 < 5 ms,
with and without the writer.
"""

from __future__ import annotations

import argparse
import contextlib
import random
import statistics
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import httpx
from tqdm import tqdm

from bench.find_mix import (
    POOL_SIZE,
    find_request,
    first_use_request,
    make_pool,
    new_anchor_body,
)
from bench.report import table, write_section
from bench.servers import anchor_server
from bench.wsload import LoadResult, measure_reply, median_result, run_load, start_server


class Writer:
    """Creates anchors over REST at a steady rate while a load runs, of classes, colours
    and places drawn from the catalogue (as a perception stream adds what it sees); every
    write invalidates the cached searches it matches and moves the ordered postings."""

    def __init__(self, http: str, rate: float, seed: int = 5) -> None:
        self.http, self.rate = http, rate
        self.rng = random.Random(seed)
        self.stop = threading.Event()
        self.writes = 0
        self.errors = 0
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        period = 1.0 / self.rate
        due = time.monotonic()
        with httpx.Client(base_url=self.http, timeout=10) as client:
            # Writes are due on a fixed schedule, so slow replies do not lower the rate.
            while True:
                due += period
                if self.stop.wait(max(0.0, due - time.monotonic())):
                    return
                try:
                    client.post("/anchors", json=new_anchor_body(self.rng)).raise_for_status()
                    self.writes += 1
                except httpx.HTTPError:
                    self.errors += 1

    def __enter__(self) -> Writer:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop.set()
        self.thread.join()


START_DELAY_S = 5.0  # spawned load workers import this module first: slow on a loaded machine


@dataclass(frozen=True, slots=True)
class Row:
    phase: str
    label: str
    result: LoadResult
    writes_per_s: float | None = None


def _reply_size(url: str, samples: int = 200) -> int:
    """The median size of find replies, over calls drawn like the pool's but not in it
    (so sizing the bare endpoint warms none of the pool's answers)."""
    probes = make_pool(samples, seed=99)
    sizes = [
        len(measure_reply(url, {"op": "call_service", "service": "/anchoring/find", "args": a}))
        for a in tqdm(probes, desc="sizing replies", unit="call", leave=False)
    ]
    return int(statistics.median(sizes))


def _load(
    url: str, pid: int, clients: int, duration: float, *, request: Any = None, warmup: float = 1.0
) -> LoadResult:
    kwargs: dict[str, Any] = {"clients": clients, "duration": duration, "warmup": warmup}
    if request is not None:
        kwargs["request"] = request
    return run_load(url, server_pid=pid, start_delay=START_DELAY_S, **kwargs)


def measure(args: argparse.Namespace) -> tuple[list[Row], dict[str, Any]]:
    """Run the first-use and the warm runs on one anchor-space size."""
    clients = [int(c) for c in args.clients.split(",")]
    rows: list[Row] = []
    started = time.monotonic()
    with anchor_server(anchors=args.anchors) as server:
        facts: dict[str, Any] = {"start_s": time.monotonic() - started}
        first = _load(
            server.url, server.pid, 10, args.first_use, request=first_use_request, warmup=0.0
        )
        facts["first_use_calls_per_client"] = first.calls / 10
        # The first commits after a start wait on the database (at 1M anchors 28-30 s each,
        # FerretDB busy after the load; then 0.1 s): one write, waited for, before the runs.
        began = time.monotonic()
        with httpx.Client(base_url=server.http, timeout=300) as client:
            client.post("/anchors", json=new_anchor_body(random.Random(1))).raise_for_status()
        facts["first_write_s"] = time.monotonic() - began
        reply_size = _reply_size(server.url)
        facts["reply_size"] = reply_size
        with start_server("bare", reply_size=reply_size) as bare:
            bare_pid = bare.process.pid
            rows.append(Row("first use", "bare", _load(bare.url, bare_pid, 10, args.first_use,
                                                      warmup=0.0)))  # fmt: skip
            rows.append(Row("first use", "find", first))
            runs: dict[tuple[str, int], list[tuple[LoadResult, float | None]]] = {}
            plan = [(c, r) for r in range(args.repeat) for c in clients]
            for c, _ in tqdm(plan, desc="warm runs (bare, find, find + writes)", unit="set"):
                targets: list[tuple[str, str, int, Callable[..., Any] | None]] = [
                    ("bare", bare.url, bare_pid, None),
                    ("find", server.url, server.pid, find_request),
                ]
                if args.write_rate > 0:
                    targets.append(("writes", server.url, server.pid, find_request))
                for label, url, pid, request in targets:
                    writer = Writer(server.http, args.write_rate) if label == "writes" else None
                    began = time.monotonic()
                    with writer or contextlib.nullcontext():
                        result = _load(url, pid, c, args.duration, request=request)
                    rate = None if writer is None else writer.writes / (time.monotonic() - began)
                    if writer is not None:
                        # Reported, not fatal: a slow commit is part of what is measured.
                        facts["write_errors"] = facts.get("write_errors", 0) + writer.errors
                    runs.setdefault((label, c), []).append((result, rate))
    for c in clients:
        for label in ("bare", "find", "writes"):
            if (label, c) not in runs:
                continue
            results = runs[(label, c)]
            rates = [r for _, r in results if r is not None]
            rows.append(
                Row(
                    "warm",
                    label,
                    median_result([r for r, _ in results]),
                    statistics.median(rates) if rates else None,
                )
            )
    return rows, facts


def render(rows: list[Row], facts: dict[str, Any], args: argparse.Namespace) -> str:
    names = {
        "bare": "bare FastAPI endpoint",
        "find": "/anchoring/find",
        "writes": f"/anchoring/find + writer at {args.write_rate:g} anchors/s",
    }
    lines = []
    verdicts = []
    for row in rows:
        bare = next(
            r.result
            for r in rows
            if r.phase == row.phase and r.label == "bare" and r.result.clients == row.result.clients
        )
        r = row.result
        ratio = r.calls_per_s / bare.calls_per_s
        cpu = "—" if r.server_cpu_us is None else f"{r.server_cpu_us:.0f}"
        name = names[row.label]
        if row.writes_per_s is not None:
            name += f" (measured {row.writes_per_s:.1f}/s)"
        lines.append([row.phase, name, r.clients, f"{r.calls_per_s:,.0f}", f"{ratio:.0%}",
                      f"{r.p50_ms:.2f}", f"{r.p99_ms:.2f}", cpu, r.errors])  # fmt: skip
        if row.label != "bare" and r.clients == 10:
            ok = ratio >= 0.6 and r.p99_ms < 5.0
            verdicts.append(
                f"{row.phase}, 10 clients, {names[row.label]}: {ratio:.0%} of the bare "
                f"endpoint's calls/s, p99 {r.p99_ms:.2f} ms — target (≥ 60%, p99 < 5 ms) "
                f"{'met' if ok else 'NOT met'}."
            )
    body = table(
        ["phase", "server", "clients", "calls/s", "of bare", "p50 ms", "p99 ms",
         "server CPU µs/call", "errors"],
        lines,
    )  # fmt: skip
    body += (
        f"\n\n{args.anchors:,} anchors (seed 0); server ready {facts['start_s']:.0f} s after "
        "its start (loading the working set from FerretDB; seeding too if the database was "
        f"new). Varied mix of {POOL_SIZE:,} distinct calls (bench/find_mix.py: "
        "class by frequency, colour, size, location, limit 1-50, offset 0-100, counts_by in "
        f"10%); median reply {facts['reply_size']} bytes, which is the bare endpoint's fixed "
        f"reply. First use: {args.first_use:g} s from the first call on the fresh server "
        f"(about {facts['first_use_calls_per_client']:,.0f} calls per client, none asked "
        f"before), and the same on a fresh bare process. Warm: medians of {args.repeat} "
        f"alternating runs of {args.duration:g} s after a 1 s warm-up, each starting "
        "elsewhere in the pool. The writer creates anchors of random catalogue classes, "
        "colours and places over REST (each a commit to FerretDB, an index update and a "
        f"change message); {facts.get('write_errors', 0)} of its writes failed (error or no "
        "reply within 10 s). One write is made before the warm runs (after first use) and "
        f"waited for: it took {facts['first_write_s']:.1f} s. Load generator, FerretDB and "
        "servers share the 2 cores.\n\n" + "\n\n".join(verdicts)
    )
    return body


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--anchors", type=int, default=6830)
    parser.add_argument("--clients", default="1,10")
    parser.add_argument("--duration", type=float, default=4.0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--first-use", type=float, default=2.0, help="seconds of first use")
    parser.add_argument("--write-rate", type=float, default=30.0, help="anchors/s (0: none)")
    parser.add_argument("--no-write", action="store_true", help="print only")
    args = parser.parse_args(argv)
    rows, facts = measure(args)
    body = render(rows, facts, args)
    print(body)
    if not args.no_write:
        write_section(
            f"find-{args.anchors}",
            f"`/anchoring/find` at {args.anchors:,} anchors vs a bare FastAPI endpoint",
            f"python -m bench.find --anchors {args.anchors} --clients {args.clients} "
            f"--duration {args.duration:g} --repeat {args.repeat} --first-use "
            f"{args.first_use:g} --write-rate {args.write_rate:g}",
            body,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

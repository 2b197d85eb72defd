"""What a find costs inside the working set, by how many anchors it matches (issue 12 point 5).

    python -m bench.find_index                       # 100,000 anchors
    python -m bench.find_index --anchors 1000000

In process, on a generated grocery space: the varied mix of :mod:`bench.find_mix` through
``AnchorIndex.search`` (page and ``total``) and ``AnchorIndex.facet`` (``counts_by``
colour), grouped by the number of matches. The baseline, on the same index and queries,
does what costs in proportion to the matches: it reads every match (``symbols`` of the
query), counts them and their colours, then sorts out the page.
First use (the first pass over the queries, right after the load) and warm (the same
queries again) are reported apart. CPU time of this thread, so other load on the machine
disturbs it less than wall time.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import time
from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any

from tqdm import tqdm

from anchoring.sim.grocery import generate_anchors
from anchoring.store import AnchorIndex, AnchorQuery, Field
from bench.find_mix import POOL
from bench.report import table, write_section
from server.services.anchoring import make_query

BUCKETS = (0, 1, 100, 1_000, 10_000, 100_000)


def _query(args: dict[str, Any]) -> AnchorQuery:
    filters = {k: v for k, v in args.items() if k in ("class", "color", "size", "location")}
    return make_query(filters, limit=args.get("limit", 100), offset=args.get("offset", 0))


def ours(index: AnchorIndex, query: AnchorQuery) -> tuple[int, dict[str, int]]:
    total = index.search(query)[1]
    return total, index.facet(query, Field.COLOR)


def proportional(index: AnchorIndex, query: AnchorQuery) -> tuple[int, dict[str, int]]:
    """Every match read (what find did before cells): count, colours, then the page."""
    anchors = [a for s in index.symbols(query) if (a := index.get(s)) is not None]
    colors = Counter(a.color for a in anchors)
    anchors.sort(key=lambda a: (-a.last_seen, a.symbol))
    stop = None if query.limit is None else query.offset + query.limit
    _ = anchors[query.offset : stop]
    return len(anchors), dict(sorted(colors.items(), key=lambda vn: (-vn[1], vn[0])))


def _bucket(total: int) -> int:
    return max(b for b in BUCKETS if total >= b)


def _time(
    fn: Callable[[AnchorIndex, AnchorQuery], tuple[int, dict[str, int]]],
    index: AnchorIndex,
    queries: Sequence[AnchorQuery],
    desc: str,
) -> tuple[list[float], list[tuple[int, dict[str, int]]]]:
    times, answers = [], []
    for query in tqdm(queries, desc=desc, unit="query", leave=False):
        t0 = time.thread_time()
        answers.append(fn(index, query))
        times.append((time.thread_time() - t0) * 1e6)
    return times, answers


def _pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q / 100 * (len(ordered) - 1)))]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--anchors", type=int, default=100_000)
    parser.add_argument("--queries", type=int, default=5000)
    parser.add_argument("--no-write", action="store_true")
    args = parser.parse_args(argv)
    with tqdm(total=args.anchors, desc="generating anchors", unit="anchor") as bar:
        anchors = generate_anchors(args.anchors, seed=0, progress=lambda n: bar.update(n - bar.n))
    started = time.perf_counter()
    index = AnchorIndex(result_cache=0)  # every search computed, the warm pass too
    index.put_many(anchors)
    load_s = time.perf_counter() - started
    del anchors
    gc.collect()
    gc.freeze()  # as the server does after its load
    queries = [_query(a) for a in POOL[: args.queries]]
    first, answers = _time(ours, index, queries, "first use")
    warm, _ = _time(ours, index, queries, "warm")  # the same queries again, not cache hits
    base, expected = _time(proportional, index, queries, "baseline")
    if answers != expected:
        raise AssertionError("the index and the baseline disagree")
    rows = []
    for bucket in BUCKETS:
        picks = [i for i, (total, _) in enumerate(answers) if _bucket(total) == bucket]
        if not picks:
            continue
        upper = next((b for b in BUCKETS if b > bucket), None)
        label = f"{bucket:,}+" if upper is None else f"{bucket:,}-{upper - 1:,}"
        label = "0" if bucket == 0 else label
        f = [first[i] for i in picks]
        w = [warm[i] for i in picks]
        b = [base[i] for i in picks]
        rows.append([label, len(picks), f"{statistics.median(f):.0f}", f"{_pct(f, 99):.0f}",
                     f"{statistics.median(w):.0f}", f"{_pct(w, 99):.0f}",
                     f"{statistics.median(b):.0f}", f"{_pct(b, 99):.0f}",
                     f"{statistics.median(b) / max(statistics.median(w), 1e-9):.0f}x"])  # fmt: skip
    body = table(
        ["matches", "queries", "first use p50 µs", "p99 µs", "warm p50 µs", "p99 µs",
         "reading every match p50 µs", "p99 µs", "baseline / warm (p50)"],
        rows,
    )  # fmt: skip
    body += (
        f"\n\n{args.anchors:,} generated anchors (seed 0) in {index.cells:,} cells, "
        f"loaded into the index in {load_s:.1f} s; the first {len(queries):,} calls of the "
        "bench.find mix (class, colour, size, location, limit, offset), each answered with "
        "its page, `total` and `counts_by` colour. Thread CPU time per query. The baseline "
        "returns the same answers (checked) by reading every match."
    )
    print(body)
    if not args.no_write:
        write_section(
            f"find-index-{args.anchors}",
            f"Find inside the working set by match count, {args.anchors:,} anchors",
            f"python -m bench.find_index --anchors {args.anchors} --queries {args.queries}",
            body,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

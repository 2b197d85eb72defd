"""``SemanticLayer.request`` in-process: first use and warm, against the naive baselines.

Per size of a simulated grocery space (6830 anchors in the embedded FerretDB, or
``--mongodb-uri``; larger ones in the store's in-memory index only, since requests never
read MongoDB), all in one run:

* **first use**: a fresh layer set up as the server sets it up before it reports healthy
  (lexicon read, its records dropped, categories warmed), then each request of a mix of
  ``--requests`` distinct WordNet words (:mod:`bench.semantic_mix`: nouns, verbs, pairs;
  limits 1, 3, 10, 40) asked once, one at a time;
* **warm**: ``--clients`` concurrent callers over the same mix, ``--warm-calls`` calls;
* **before issue 12** (6830 only): the layer without the lexicon, as it was: each new word
  searched in NLTK (WordNet loaded, its synsets read on demand), on ``--before`` words;
* **naive per category**: the seed's ranking computed once per category present — NLTK
  ``path_similarity`` of the word's first sense to each category's synset, then the best
  categories' most recent anchors — on ``--naive`` words, NLTK's synsets all read first;
* **naive per anchor**: the seed's ranking as written — ``path_similarity`` to every
  anchor's synset, then a sort — on ``--naive-anchor`` words (above 6830 anchors timed on
  2000 anchors and scaled: it is linear).

Counters show what a first request costs: NLTK calls and file reads (0), lexicon lookups,
vectorised closure queries (one per query synset, over all categories at once) and anchors
scanned (0). Medians and p99 of this run only.

::

    python -m bench.semantic                                  # 6830, 100k, 1M
    python -m bench.semantic --sizes 6830 --requests 1000     # quick
    python -m bench.semantic --no-write
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import gc
import statistics
import sys
import tempfile
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from bench.report import table, write_section
from bench.semantic_mix import percentile, wordnet_mix


@dataclass(frozen=True, slots=True)
class Timing:
    label: str
    requests: int
    p50_ms: float
    p99_ms: float
    calls_per_s: float | None = None
    note: str = ""

    @classmethod
    def of(cls, label: str, ms: Sequence[float], note: str = "") -> Timing:
        return cls(label, len(ms), statistics.median(ms), percentile(ms, 99), None, note)


@contextlib.contextmanager
def _database(uri: str | None) -> Iterator[str]:
    if uri:
        yield uri
        return
    from anchoring.store.embedded import EmbeddedFerretDB, free_port

    with (
        tempfile.TemporaryDirectory(prefix="bench-semantic-") as tmp,
        EmbeddedFerretDB(Path(tmp), port=free_port()) as db,
    ):
        yield db.uri


async def _layer(store: Any, anchors: Sequence[Any], *, lexicon: bool) -> Any:
    from semantic.layer import SemanticConfig, SemanticLayer

    layer = SemanticLayer(store, SemanticConfig(maintain_hypernyms=False, lexicon=lexicon))
    await layer.start()
    await layer.wait_ready()
    if lexicon and layer.lexicon is not None:
        layer.lexicon.forget()  # a first use as after a start: no record made yet
    if len(store.index) == 0:
        if len(anchors) <= 20000:
            await store.import_anchors(await layer.annotate(list(anchors)), notify=False)
        else:
            store.index.put_many(await layer.annotate(list(anchors)))  # memory only
    await layer.warm()
    # As the server does once it is ready: long-lived state out of the collector's scans.
    gc.collect()
    gc.freeze()
    return layer


async def _first_use(layer: Any, mix: Sequence[Mapping[str, Any]], label: str) -> Timing:
    times = []
    for args in tqdm(mix, desc=label, unit="request", leave=False):
        start = time.perf_counter()
        await layer.request(**args)
        times.append((time.perf_counter() - start) * 1000)
    return Timing.of(label, times)


async def _warm(layer: Any, mix: Sequence[Mapping[str, Any]], calls: int, clients: int) -> Timing:
    latencies: list[float] = []
    bar = tqdm(total=calls, desc="warm, concurrent callers", unit="call", leave=False)

    async def caller(k: int) -> None:
        for n in range(k, calls, clients):
            t0 = time.perf_counter()
            await layer.request(**mix[n % len(mix)])
            latencies.append((time.perf_counter() - t0) * 1000)
            bar.update(1)
            await asyncio.sleep(0)

    wall = time.perf_counter()
    await asyncio.gather(*(caller(k) for k in range(clients)))
    wall = time.perf_counter() - wall
    bar.close()
    t = Timing.of(f"ours, warm ({clients} concurrent callers)", latencies)
    return Timing(t.label, t.requests, t.p50_ms, t.p99_ms, calls / wall)


def _first_sense(wordnet: Any, args: Mapping[str, Any]) -> str | None:
    word = args.get("noun") or args.get("verb")
    senses = wordnet.senses(str(word), "n" if args.get("noun") else "v")
    return senses[0] if senses else None


def _naive_per_category(layer: Any, wordnet: Any, mix: Sequence[Mapping[str, Any]]) -> Timing:
    """The seed's ranking once per category: NLTK similarity per category present, then
    the best categories' recent anchors (the layer's view) up to the limit."""
    present = layer.view.present().refs
    times = []
    for args in tqdm(mix, desc="naive per category", unit="request", leave=False):
        start = time.perf_counter()
        sense = _first_sense(wordnet, args)
        if sense is not None:
            scored = sorted(
                ((wordnet.path_similarity(sense, ref.synset) or 0.0, ref.category)
                 for ref in present),
                reverse=True,
            )  # fmt: skip
            out: list[Any] = []
            for _, category in scored:
                out.extend(layer.view.recent(category, int(args["limit"]) - len(out)))
                if len(out) >= int(args["limit"]):
                    break
        times.append((time.perf_counter() - start) * 1000)
    return Timing.of("naive per category (NLTK, once per category)", times)


def _naive_per_anchor(
    anchors: Sequence[Any], wordnet: Any, mix: Sequence[Mapping[str, Any]], size: int
) -> Timing:
    """The seed's ranking as written: NLTK similarity to every anchor, sorted."""
    sample = anchors if size <= 6830 else anchors[:2000]
    times = []
    for args in tqdm(mix, desc="naive per anchor", unit="request", leave=False):
        start = time.perf_counter()
        sense = _first_sense(wordnet, args)
        if sense is not None:
            scores = [(wordnet.path_similarity(sense, a.synset) or 0.0, a.symbol) for a in sample]
            scores.sort(reverse=True)
        times.append((time.perf_counter() - start) * 1000 * size / len(sample))
    note = "" if len(sample) == size else "timed on 2,000 anchors, scaled"
    return Timing.of("naive per anchor (NLTK, once per anchor)", times, note)


async def measure(size: int, uri: str, args: argparse.Namespace) -> tuple[list[Timing], str]:
    from anchoring.sim.grocery import generate_anchors
    from anchoring.store import AnchorStore, StoreConfig
    from semantic.wordnet import WordNet

    mix = wordnet_mix(args.requests, seed=args.seed)
    with tqdm(total=size, desc=f"generating {size:,} anchors", unit="anchor") as bar:
        anchors = generate_anchors(size, seed=0, progress=lambda n: bar.update(n - bar.n))
    store = AnchorStore(StoreConfig(uri, database=f"bench_semantic_{size}", timeout_s=60.0))
    await store.open()
    rows: list[Timing] = []
    try:
        layer = await _layer(store, anchors, lexicon=True)
        before = layer.counters()
        rows.append(await _first_use(layer, mix, "ours, first use (one at a time)"))
        cost = layer.counters().minus(before)
        rows.append(await _warm(layer, mix, args.warm_calls, args.clients))
        categories = len(layer.view.present().refs)
        per = len(mix)
        counters = (
            f"Per first request ({per:,} of them, {categories} categories present): NLTK "
            f"calls {cost.nltk_calls / per:.2f}, NLTK file reads {cost.nltk_file_reads / per:.2f}, "
            f"lexicon lookups {cost.lexicon_lookups / per:.1f}, records made "
            f"{cost.records_built / per:.1f}, vectorised closure queries "
            f"{cost.closure_queries / per:.1f} (each over all {categories} categories), "
            f"closure matrices built {cost.closure_builds}, anchors scanned "
            f"{cost.anchors_scanned}."
        )
        if size == min(args.sizes) and args.before > 0:
            old = await _layer(store, anchors, lexicon=False)
            old.wordnet.load()  # as the server had it: loaded in the background at start
            rows.append(
                await _first_use(
                    old, mix[: args.before], "before issue 12, first use (NLTK Search)"
                )
            )
            await old.close()
        wordnet = WordNet()
        wordnet.load()
        wordnet.read_all()  # the baselines at their fastest: no synset is read from a file
        if args.naive > 0:
            rows.append(_naive_per_category(layer, wordnet, mix[: args.naive]))
        if args.naive_anchor > 0:
            rows.append(_naive_per_anchor(anchors, wordnet, mix[: args.naive_anchor], size))
        await layer.close()
    finally:
        await store.close()
    return rows, counters


def render(size: int, rows: Sequence[Timing]) -> list[list[object]]:
    first = rows[0].p50_ms
    out: list[list[object]] = []
    for r in rows:
        rate = "" if r.calls_per_s is None else f"{r.calls_per_s:,.0f}"
        label = r.label + (f" ({r.note})" if r.note else "")
        out.append([f"{size:,}", label, r.requests, f"{r.p50_ms:.3f}", f"{r.p99_ms:.3f}", rate,
                    f"{r.p50_ms / first:,.1f}x"])  # fmt: skip
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.semantic", description=__doc__)
    parser.add_argument("--sizes", default="6830,100000,1000000")
    parser.add_argument("--requests", type=int, default=2000, help="distinct requests")
    parser.add_argument("--warm-calls", type=int, default=20000)
    parser.add_argument("--clients", type=int, default=10)
    parser.add_argument("--before", type=int, default=100, help="words, 0 to skip")
    parser.add_argument("--naive", type=int, default=200, help="words, 0 to skip")
    parser.add_argument("--naive-anchor", type=int, default=5, help="words, 0 to skip")
    parser.add_argument("--seed", type=int, default=0, help="of the query mix")
    parser.add_argument("--mongodb-uri")
    parser.add_argument("--no-write", action="store_true", help="do not update docs/benchmarks.md")
    args = parser.parse_args(argv)
    args.sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    rows: list[list[object]] = []
    notes = []
    with _database(args.mongodb_uri) as uri:
        for size in args.sizes:
            timings, counters = asyncio.run(measure(size, uri, args))
            rows.extend(render(size, timings))
            notes.append(f"{size:,} anchors. {counters}")
    headers = ["anchors", "method", "requests", "p50 ms", "p99 ms", "calls/s",
               "p50 / ours first use"]  # fmt: skip
    body = (
        table(headers, rows)
        + "\n\n"
        + "\n\n".join(notes)
        + f"\n\nMix: {args.requests:,} distinct requests over WordNet words (seed {args.seed}; "
        "65% nouns, 25% verbs, 10% noun + verb; limits 1, 3, 10, 40), each a first use in "
        "the 'first use' rows. 'p50 / ours first use' compares medians of this run."
    )
    print(body)
    if not args.no_write:
        write_section(
            "semantic",
            "Semantic requests in-process (`SemanticLayer.request`)",
            "python -m bench.semantic " + " ".join(argv if argv is not None else sys.argv[1:]),
            body,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

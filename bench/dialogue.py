"""Dialogue bridge latency: utterance → answer text, through the real server.

Measured per turn, cycling through a fixed script of utterances (the seed's Table 6.1 and
other phrasings, follow-ups included), with the bridge's vocabulary built from the
server's categories as in production:

* **understand**: the grammar alone (tokenize, parse, SISR tags), no I/O;
* **calls** (baseline): the bare service round trips the turn made (``/semantic/request``,
  ``/anchoring/find``, ``/anchoring/get`` with the same arguments, one after the other),
  replayed right after the turn;
* **turn**: the whole bridge turn — understanding, the call(s), reply parsing, phrasing.

First use comes first, right after the server reports healthy (it is not warmed up):
``--new-words`` turns that each ask for a word the server has never heard ("do we have any
gazpacho", "where is the spillikin", ...: one-word WordNet nouns drawn with a fixed seed,
none of them a category), then the first pass over the script ("cold": its own words are
new too). Then ``--repeats`` runs of ``--turns`` turns each; the table gives the median
over the runs of each run's p50 and p99 (and the worst run's p99). Targets: turn p99 < 50
ms on the 6830-anchor space (issue 4), also for turns with never-heard words (issue 12).

    python -m bench.dialogue                       # starts FerretDB + anchor-server (6830)
    python -m bench.dialogue --url ws://127.0.0.1:9090/ --repeats 5 --turns 400
    python -m bench.dialogue --offline --no-write  # canned replies: the bridge alone
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import statistics
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from tqdm import tqdm

from bench.report import table, write_section
from bench.servers import anchor_server
from dialogue_bridge.client import RosbridgeClient
from dialogue_bridge.dialogue import ANCHORING_FIND, DialogueBridge, ServiceCaller
from dialogue_bridge.errors import DialogueBridgeError
from dialogue_bridge.understanding import Understander

SCRIPT: tuple[str, ...] = (
    "I would like something to eat",
    "the cheese",
    "where is it",
    "I am thirsty, is there something to drink?",
    "the first one",
    "Do you know if we have any beverage?",
    "I would like a fruit",
    "Find me some food",
    "Do you know if we have any solid food?",
    "where is the milk",
    "and the bread?",
    "could you bring me a red apple from the fruit bowl",
    "what is in the fridge",
    "do we have any wine",
    "the red one",
    "I want a coffee mug",
    "the one in the cupboard",
    "the second one",
    "where is it",
    "what can I eat",
    "what can I stir with",
    "where are the forks",
    "which room is the soap in",
    "where is milk 5",
    "do we have any whiskey",
    "yes please",
    "do you have any kombucha",
    "tell me a joke",
    "thank you",
)


NEW_WORD_TEMPLATES: tuple[str, ...] = (
    "do we have any {}",
    "I would like a {}",
    "where is the {}",
    "I need a {}",
    "is there a {} to eat",
    "do you have some {}",
)


def new_word_utterances(count: int, seed: int = 0) -> list[str]:
    """``count`` utterances, each about a different one-word WordNet noun that is not a
    category of the grocery space (words a user may say that the server never heard).

    Raises:
        WordNetUnavailableError: no WordNet corpus.
    """
    import random

    from anchoring.sim.grocery import load_catalogue
    from semantic.lexicon_cache import load_lexicon
    from semantic.wordnet import WordNet

    categories = {c.category for c in load_catalogue().categories}
    lexicon = load_lexicon(WordNet())
    words = sorted(
        w
        for w in lexicon.data.index["n"]
        if w.isalpha() and w.isascii() and len(w) >= 4 and w not in categories
    )
    chosen = random.Random(seed).sample(words, count)
    return [NEW_WORD_TEMPLATES[i % len(NEW_WORD_TEMPLATES)].format(w) for i, w in enumerate(chosen)]


@dataclass
class _Canned:
    """In-process stand-in for ``--offline``: replies shaped like the server's."""

    def _candidates(self, n: int, category: str) -> list[dict[str, Any]]:
        colors = ("red", "green", "yellow", "white", "blue")
        return [
            {
                "symbol": f"{category}-{i + 1}",
                "category": category,
                "synset": f"{category}.n.01",
                "score": 1.0,
                "color": colors[i % len(colors)],
                "size": ("small", "medium", "large")[i % 3],
                "location": ("fridge", "shelf", "kitchen_table")[i % 3],
                "room": "kitchen",
            }
            for i in range(n)
        ]

    async def call_service(
        self,
        service: str,
        args: Mapping[str, Any] | None = None,
        *,
        timeout: float | None = None,  # noqa: ASYNC109 (the ServiceCaller protocol)
    ) -> Mapping[str, Any]:
        args = args or {}
        if service == ANCHORING_FIND:
            anchors = self._candidates(5, str(args.get("class") or "apple"))
            for a in anchors:
                a["class"] = a.pop("category")
            return {"anchors": anchors, "total": 5}
        if service == "/anchoring/get":
            return {"anchor": self._candidates(1, "milk")[0]}
        if service == "/anchoring/categories":
            return {"categories": [{"category": "apple", "synset": "apple.n.01", "count": 5}]}
        noun = str(args.get("noun") or "apple")
        return {"answer_type": "exact", "candidates": self._candidates(4, noun), "ancestor": None}


class _Recorder:
    """Wraps a caller and remembers the calls of the last turn (to replay as baseline)."""

    def __init__(self, inner: ServiceCaller) -> None:
        self.inner = inner
        self.calls: list[tuple[str, dict[str, Any]]] = []

    async def call_service(
        self,
        service: str,
        args: Mapping[str, Any] | None = None,
        *,
        timeout: float | None = None,  # noqa: ASYNC109 (the ServiceCaller protocol)
    ) -> Mapping[str, Any]:
        self.calls.append((service, dict(args or {})))
        return await self.inner.call_service(service, args, timeout=timeout)


@dataclass
class Samples:
    new_words: list[float] = field(default_factory=list)  # turns about never-heard words
    cold: list[float] = field(default_factory=list)  # first pass: turn ms
    runs: list[dict[str, list[float]]] = field(default_factory=list)
    calls_per_turn: list[int] = field(default_factory=list)


def percentile(values: Sequence[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


async def _turn(
    bridge: DialogueBridge,
    understander: Understander,
    recorder: _Recorder,
    caller: ServiceCaller,
    utterance: str,
) -> tuple[float, float, float | None, int]:
    started = time.perf_counter()
    understander.understand(utterance)
    understood = (time.perf_counter() - started) * 1000
    recorder.calls.clear()
    started = time.perf_counter()
    await bridge.handle(utterance)
    turn = (time.perf_counter() - started) * 1000
    calls = list(recorder.calls)
    bare: float | None = None
    if calls:
        # Baseline: the same calls, bare and sequential, right after the turn.
        started = time.perf_counter()
        for service, args in calls:
            with contextlib.suppress(DialogueBridgeError):  # a failing service is timed too
                await caller.call_service(service, args)
        bare = (time.perf_counter() - started) * 1000
    return understood, turn, bare, len(calls)


async def run(
    caller: ServiceCaller, *, turns: int, repeats: int, new_words: Sequence[str] = ()
) -> Samples:
    understander = Understander()
    recorder = _Recorder(caller)
    bridge = DialogueBridge(recorder, understander)
    await bridge.refresh_vocabulary()  # the grammar of the server's categories
    samples = Samples()
    total = len(new_words) + len(SCRIPT) + turns * repeats
    progress = tqdm(total=total, desc="dialogue turns", unit="turn")
    for utterance in new_words:
        bridge.reset()
        _, turn, _, _ = await _turn(bridge, understander, recorder, caller, utterance)
        samples.new_words.append(turn)
        progress.update()
    for utterance in SCRIPT:
        _, turn, _, _ = await _turn(bridge, understander, recorder, caller, utterance)
        samples.cold.append(turn)
        progress.update()
    for _ in range(repeats):
        run_samples: dict[str, list[float]] = {
            "understand": [],
            "calls": [],
            "turn": [],
            "overhead": [],
        }
        bridge.reset()
        for i in range(turns):
            if i % len(SCRIPT) == 0:
                bridge.reset()
            utterance = SCRIPT[i % len(SCRIPT)]
            understood, turn, bare, n = await _turn(
                bridge, understander, recorder, caller, utterance
            )
            run_samples["understand"].append(understood)
            run_samples["turn"].append(turn)
            if bare is not None:
                run_samples["calls"].append(bare)
                run_samples["overhead"].append(turn - bare)  # the bridge's own share
            samples.calls_per_turn.append(n)
            progress.update()
        samples.runs.append(run_samples)
    progress.close()
    return samples


def report(samples: Samples, *, mode: str, turns: int, repeats: int) -> tuple[str, bool]:
    """The Markdown body, and whether the target is met."""
    rows: list[list[object]] = []
    medians: dict[str, float] = {}
    for name in ("understand", "calls", "turn", "overhead"):
        runs = [r[name] for r in samples.runs if r[name]]
        p50 = statistics.median(statistics.median(v) for v in runs)
        p99s = [percentile(v, 0.99) for v in runs]
        medians[name] = p50
        rows.append(
            [
                name,
                sum(len(v) for v in runs),
                f"{p50:.2f}",
                f"{statistics.median(p99s):.2f}",
                f"{max(p99s):.2f}",
                f"{max(max(v) for v in runs):.2f}",
            ]
        )
    turn_p99 = statistics.median(percentile(r["turn"], 0.99) for r in samples.runs)
    met = turn_p99 < 50.0
    first_use = ""
    if samples.new_words:
        new_p99 = percentile(samples.new_words, 0.99)
        met = met and new_p99 < 50.0
        first_use = (
            f"First use, right after the server reported healthy: {len(samples.new_words)} "
            f"turns each about a word never heard before: turn p50 "
            f"{statistics.median(samples.new_words):.1f} ms, p99 {new_p99:.1f} ms, max "
            f"{max(samples.new_words):.1f} ms. Target p99 < 50 ms: "
            f"{'met' if new_p99 < 50.0 else 'NOT met'}."
        )
    calls = statistics.mean(samples.calls_per_turn) if samples.calls_per_turn else 0.0
    body = "\n\n".join(
        [
            table(
                [
                    "measure (ms)",
                    "samples",
                    "p50 (median of runs)",
                    "p99 (median of runs)",
                    "p99 (worst run)",
                    "max",
                ],
                rows,
            ),
            f"Turn / bare calls (median p50): {medians['turn'] / medians['calls']:.2f}x; "
            f"*overhead* is a turn minus its own calls replayed bare, per turn that makes "
            f"calls: {medians['overhead']:.2f} ms at the median ({calls:.2f} calls a turn on "
            f"average). Target turn p99 < 50 ms: {'met' if met else 'NOT met'} "
            f"({turn_p99:.2f} ms).",
            *([first_use] if first_use else []),
            f"Then the first pass over the script (its words new too): turn p50 "
            f"{statistics.median(samples.cold):.1f} ms, max {max(samples.cold):.1f} ms.",
            f"Mode: {mode}; {len(SCRIPT)}-utterance script (Table 6.1, follow-ups, where, "
            f"inventory, instruments, similar, unknown words), {repeats} runs of {turns} turns.",
        ]
    )
    return body, met


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    target = parser.add_mutually_exclusive_group()
    target.add_argument("--url", help="a running anchor server, e.g. ws://127.0.0.1:9090/")
    target.add_argument("--offline", action="store_true", help="canned replies, no server")
    parser.add_argument("--anchors", type=int, default=6830, help="space to start (no --url)")
    parser.add_argument("--turns", type=int, default=400, help="turns per run")
    parser.add_argument("--repeats", type=int, default=5, help="runs (medians over them)")
    parser.add_argument(
        "--new-words", type=int, default=300, help="first-use turns about never-heard words"
    )
    parser.add_argument("--no-write", action="store_true", help="do not update docs/benchmarks.md")
    args = parser.parse_args(argv)

    new_words = new_word_utterances(args.new_words) if args.new_words > 0 else []

    async def over(url: str) -> Samples:
        async with RosbridgeClient(url, timeout=30.0) as client:
            return await run(client, turns=args.turns, repeats=args.repeats, new_words=new_words)

    if args.offline:
        mode = "offline (canned replies, no network)"
        samples = asyncio.run(
            run(_Canned(), turns=args.turns, repeats=args.repeats, new_words=new_words)
        )
    elif args.url:
        mode = f"running server {args.url}"
        samples = asyncio.run(over(args.url))
    else:
        with anchor_server(anchors=args.anchors, warm_up=False) as server:
            mode = f"anchor-server on FerretDB, {args.anchors} anchors, started by bench.servers"
            samples = asyncio.run(over(server.url))
    body, _ = report(samples, mode=mode, turns=args.turns, repeats=args.repeats)
    print(body)
    if not args.no_write:
        if args.offline:
            command = "python -m bench.dialogue --offline"
        elif args.url:
            command = f"python -m bench.dialogue --url {args.url}"
        else:
            command = f"python -m bench.dialogue --anchors {args.anchors}"
        command += f" --turns {args.turns} --repeats {args.repeats} --new-words {args.new_words}"
        write_section("dialogue", "Dialogue bridge: utterance to answer text", command, body)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""``anchor-sim``: generate simulated grocery anchor spaces.

Examples::

    anchor-sim catalogue                                   # the 128 categories
    anchor-sim generate --anchors 6830 --seed 0 --out var/sim/space.jsonl
    anchor-sim generate --anchors 100000 --uri mongodb://127.0.0.1:27117/ --drop
    anchor-sim generate --counts counts.json --uri ...     # {synset: count}
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import sys
from collections.abc import Callable, Sequence
from datetime import datetime
from pathlib import Path

from tqdm import tqdm

from anchoring.errors import AnchoringError
from anchoring.model import Anchor
from anchoring.sim.grocery import (
    DEFAULT_ANCHORS,
    DEFAULT_CATEGORIES,
    DEFAULT_EPOCH,
    generate_anchors,
    load_catalogue,
)
from anchoring.store import AnchorStore, StoreConfig


def anchor_json(anchor: Anchor) -> dict[str, object]:
    """A JSON-lines record of an anchor (arrays as flat lists)."""
    return {
        "symbol": anchor.symbol,
        "class": anchor.category,
        "synset": anchor.synset,
        "color": anchor.color,
        "size": anchor.size,
        "location": anchor.location,
        "room": anchor.room,
        "position": list(anchor.position),
        "extent": list(anchor.extent),
        "probability": anchor.class_probability,
        "created": anchor.created,
        "last_seen": anchor.last_seen,
        "color_histogram": anchor.color_histogram.ravel().round(6).tolist()
        if anchor.color_histogram is not None
        else None,
        "fsum": anchor.fsum.ravel().round(6).tolist() if anchor.fsum is not None else None,
    }


def _parse_epoch(text: str | None) -> float:
    if text is None:
        return DEFAULT_EPOCH
    if text == "now":
        return datetime.now().timestamp()
    return datetime.fromisoformat(text).timestamp()


def _load_counts(path: Path) -> dict[str, int]:
    raw = json.loads(path.read_text())
    if not isinstance(raw, dict) or not all(
        isinstance(k, str) and isinstance(v, int) and v >= 0 for k, v in raw.items()
    ):
        raise ValueError(f"{path}: expected a JSON object of {{synset: non-negative count}}")
    return raw


async def _write_to_store(
    anchors: Sequence[Anchor],
    uri: str,
    database: str,
    drop: bool,
    progress: Callable[[int], object],
) -> int:
    store = AnchorStore(StoreConfig(uri, database=database, timeout_s=30.0))
    async with store:
        if drop:
            await store.drop()
        if len(store.index):
            raise AnchoringError(
                f"the anchor space {database!r} at {uri} holds {len(store.index)} anchors; "
                "use --drop to replace it"
            )
        return await store.import_anchors(anchors, notify=False, progress=progress)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="anchor-sim", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    cat = sub.add_parser("catalogue", help="list the grocery categories")
    cat.add_argument("--json", action="store_true")
    gen = sub.add_parser("generate", help="generate an anchor space")
    gen.add_argument("--anchors", type=int, default=DEFAULT_ANCHORS)
    gen.add_argument("--categories", type=int, default=DEFAULT_CATEGORIES)
    gen.add_argument("--seed", type=int, default=0)
    gen.add_argument("--counts", type=Path, help="JSON file of {synset: count}")
    gen.add_argument(
        "--epoch", help="ISO time of 'now' in the space, or 'now' (default 2026-01-01)"
    )
    target = gen.add_mutually_exclusive_group()
    target.add_argument("--out", type=Path, help="write JSON lines here ('-' for stdout)")
    target.add_argument("--uri", help="write into this MongoDB (default $MONGODB_URI)")
    gen.add_argument("--database", default=os.environ.get("ANCHOR_DATABASE", "anchor_space"))
    gen.add_argument("--drop", action="store_true", help="replace an existing anchor space")
    gen.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)

    try:
        if args.command == "catalogue":
            catalogue = load_catalogue()
            if args.json:
                rows = [
                    {"category": c.category, "synset": c.synset, "weight": c.weight}
                    for c in catalogue.categories
                ]
                print(json.dumps(rows, indent=1))
            else:
                for c in catalogue.categories:
                    print(
                        f"{c.category:24s} {c.synset:28s} {c.weight:6.0f}  {' '.join(c.locations)}"
                    )
            return 0

        counts = _load_counts(args.counts) if args.counts else None
        total = sum(counts.values()) if counts else args.anchors
        uri: str | None = args.uri or (None if args.out else os.environ.get("MONGODB_URI"))
        if uri is None and args.out is None:
            parser.error("give --out FILE, --uri URI, or set MONGODB_URI")
        with tqdm(total=total, desc="generating", unit="anchor", disable=args.quiet) as bar:
            made = [0]

            def progress(n: int) -> None:
                bar.update(n - made[0])
                made[0] = n

            anchors = generate_anchors(
                args.anchors,
                seed=args.seed,
                n_categories=args.categories,
                counts=counts,
                epoch=_parse_epoch(args.epoch),
                progress=progress,
            )
        if args.out is not None:
            out = sys.stdout if str(args.out) == "-" else open(args.out, "w")  # noqa: SIM115
            with out:
                for anchor in tqdm(anchors, desc="writing", unit="anchor", disable=args.quiet):
                    out.write(json.dumps(anchor_json(anchor)) + "\n")
            print(f"wrote {len(anchors)} anchors to {args.out}", file=sys.stderr)
            return 0
        assert uri is not None
        store_bar = tqdm(total=len(anchors), desc="storing", unit="anchor", disable=args.quiet)
        with store_bar:
            n = asyncio.run(
                _write_to_store(anchors, uri, args.database, args.drop, store_bar.update)
            )
        print(f"stored {n} anchors in {args.database} at {uri}", file=sys.stderr)
        return 0
    except (AnchoringError, OSError, ValueError) as exc:
        print(f"anchor-sim: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    raise SystemExit(main())

"""The find requests of ``bench.find``: a varied mix the way dialogue managers ask.

The mix is a pool of distinct ``/anchoring/find`` calls drawn once from a fixed seed over
the grocery catalogue: a class (by its frequency) in 75% of them, a colour in 40% (mostly
one the class comes in), a size in 25%, a location in 30% (mostly one where the class is
kept), a query without a class about a colour, size or place otherwise; ``limit`` 1-50,
``offset`` 0 in 60% else 5-100, and ``counts_by`` in 10%. The pool is ten times the size
of the server's result cache (4,096), and each load run starts at a different place of
it, so repeated runs do not turn into cache hits. Some draws match nothing ("a violet
milk"), as users' questions do.
"""

from __future__ import annotations

import itertools
import os
import random
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Final

import orjson

from anchoring.model import ColorName, SizeName
from anchoring.sim.grocery import load_catalogue

POOL_SIZE: Final = 40_000
_CATALOGUE: Final = load_catalogue()
_CATEGORIES: Final = sorted(_CATALOGUE.categories, key=lambda c: -c.weight)[:128]
_COLORS: Final = [c.value for c in ColorName]
_SIZES: Final = [s.value for s in SizeName]
_LOCATIONS: Final = sorted(_CATALOGUE.locations)
_LIMITS: Final = (1, 3, 5, 10, 10, 20, 50)
_OFFSETS: Final = (5, 10, 20, 50, 100)
_COUNTS_BY: Final = ("color", "location", "size", "class")
_CUMULATIVE: Final = list(itertools.accumulate(c.weight for c in _CATEGORIES))
_OWN_COLORS: Final = {c.category: list(c.colors) for c in _CATEGORIES}
_OWN_PLACES: Final = {c.category: list(c.locations) for c in _CATEGORIES}


def _draw(rng: random.Random) -> dict[str, Any]:
    spec = rng.choices(_CATEGORIES, cum_weights=_CUMULATIVE)[0]
    args: dict[str, Any] = {}
    with_class = rng.random() < 0.75
    if with_class:
        args["class"] = spec.category
    if rng.random() < (0.4 if with_class else 0.6):
        own = _OWN_COLORS[spec.category]
        args["color"] = (
            rng.choice(own) if with_class and rng.random() < 0.8 else rng.choice(_COLORS)
        )
    if rng.random() < 0.25:
        args["size"] = rng.choice(_SIZES)
    if rng.random() < (0.3 if with_class else 0.5):
        places = _OWN_PLACES[spec.category]
        args["location"] = rng.choice(places if rng.random() < 0.8 else _LOCATIONS)
    if not args:
        args["location"] = rng.choice(_LOCATIONS)
    args["limit"] = rng.choice(_LIMITS)
    if rng.random() >= 0.6:
        args["offset"] = rng.choice(_OFFSETS)
    if rng.random() < 0.1:
        args["counts_by"] = rng.choice(_COUNTS_BY)
    return args


def make_pool(size: int = POOL_SIZE, seed: int = 12) -> list[dict[str, Any]]:
    """``size`` distinct find argument dicts (the same for a given seed)."""
    rng = random.Random(seed)
    seen: set[tuple[tuple[str, Any], ...]] = set()
    pool: list[dict[str, Any]] = []
    while len(pool) < size:
        args = _draw(rng)
        key = tuple(sorted(args.items()))
        if key not in seen:
            seen.add(key)
            pool.append(args)
    return pool


def _cached_pool(size: int = POOL_SIZE, seed: int = 12) -> list[dict[str, Any]]:
    """:func:`make_pool`, kept in ``var/bench`` (drawing takes about a second, and every
    load worker process needs the pool before its start time)."""
    # As anchoring.store.embedded.var_dir, without importing pymongo into every worker.
    var = os.environ.get("ANCHOR_VAR_DIR") or Path(__file__).resolve().parents[1] / "var"
    path = Path(var) / "bench" / f"find-pool-{size}-{seed}-v1.json"
    try:
        pool: list[dict[str, Any]] = orjson.loads(path.read_bytes())
        if len(pool) == size:
            return pool
    except (OSError, ValueError):
        pass
    pool = make_pool(size, seed)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_bytes(orjson.dumps(pool))
    tmp.replace(path)
    return pool


POOL: Final = _cached_pool()
# Each worker process starts somewhere else in the pool (a run's workers are new processes).
_START: Final = random.Random(os.getpid()).randrange(POOL_SIZE)
_STRIDE: Final = POOL_SIZE // 10


def find_request(client: int, n: int) -> Mapping[str, Any]:
    """The n-th call of a client in a warm run: consecutive entries of the pool from a
    place that differs per run and per client."""
    args = POOL[(_START + client * _STRIDE + n) % POOL_SIZE]
    return {"op": "call_service", "service": "/anchoring/find", "args": args}


def first_use_request(client: int, n: int) -> Mapping[str, Any]:
    """The n-th call of a client on a fresh server: each client walks its own tenth of the
    pool from its start, so no call repeats one asked before (while n < POOL_SIZE / 10)."""
    args = POOL[(client * _STRIDE + n) % POOL_SIZE]
    return {"op": "call_service", "service": "/anchoring/find", "args": args}


def new_anchor_body(rng: random.Random) -> dict[str, Any]:
    """A ``POST /anchors`` body: a catalogue class (by frequency) in one of its colours and
    places, of any size."""
    spec = rng.choices(_CATEGORIES, cum_weights=_CUMULATIVE)[0]
    place = rng.choice(_OWN_PLACES[spec.category])
    return {
        "class": spec.category,
        "synset": spec.synset,
        "color": rng.choice(_OWN_COLORS[spec.category]),
        "size": rng.choice(_SIZES),
        "location": place,
        "room": _CATALOGUE.locations[place].room,
    }

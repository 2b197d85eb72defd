"""Grocery-scale percept frames: a robot at work in a simulated anchor space of any size.

The frames of ``bench.matching`` and of the match model's scale check (``anchor-eval
train``): each percept re-observes an anchor of a space made by
:func:`anchoring.sim.grocery.generate_anchors` (1 cm position noise, jittered colour
histogram and f-sum, CNN-like hypotheses with a wrong top class 27% of the time) or shows a
never-seen item where nothing of its description stands (:class:`NewObjects`).

* :func:`warm_frames`: the robot looks at one place (15 anchors within 0.5 m of a random
  anchor, 5 new objects there) for ``per_visit`` frames, then moves on;
* :func:`cold_frames`: 15 random anchors anywhere and 5 new objects at random places, each
  frame;
* :func:`spread`: a space laid out as houses of the kitchen's density, 10 m apart.

:func:`run_warm` anchors warm frames through an :class:`AnchorManager` and scores them.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from anchoring.management import Action, AnchorManager
from anchoring.model import COLOR_HIST_BINS, FSUM_SHAPE, Anchor, ColorName, SizeName
from anchoring.perception.percept import Classification, PerceptAttributes
from anchoring.sim.grocery import DEFAULT_ANCHORS, generate_anchors

PERCEPTS = 20
NEW_PER_FRAME = 5
SEEN_PER_FRAME = PERCEPTS - NEW_PER_FRAME
HOUSE_SPACING_M = 10.0
VIEW_RADIUS_M = 0.5
TWIN_RADIUS_M = 0.3
WRONG_TOP = 0.27  # §4.3.2: top-1 73%


# -- the anchor space ------------------------------------------------------------------------


def spread(anchors: Sequence[Anchor], seed: int) -> tuple[list[Anchor], int]:
    """Put ``anchors`` into ``ceil(n / 6830)`` houses on a square grid (module docs).

    Returns the moved anchors and the number of houses.
    """
    n = len(anchors)
    houses = max(1, math.ceil(n / DEFAULT_ANCHORS))
    if houses == 1:
        return list(anchors), 1
    side = math.ceil(math.sqrt(houses))
    rng = np.random.default_rng(seed)
    house = rng.permutation(n) % houses
    offsets = np.stack(
        [(house % side) * HOUSE_SPACING_M, (house // side) * HOUSE_SPACING_M, np.zeros(n)],
        axis=1,
    )
    out = []
    for a, off in zip(anchors, offsets.tolist(), strict=True):
        pos = (
            round(a.position[0] + off[0], 4),
            round(a.position[1] + off[1], 4),
            a.position[2],
        )
        history = tuple(replace(o, position=pos) for o in a.history)
        out.append(a.replace(position=pos, history=history))
    return out, houses


# -- frames ----------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Frame:
    t: float
    percepts: list[PerceptAttributes]
    colors: list[str]
    sizes: list[str]
    sources: list[str | None]  # the anchor a percept re-observes; None for a new object
    objects: list[int]  # a new object's id (its identity across frames); -1 for anchors


@dataclass(frozen=True, slots=True)
class _Object:
    """Something the simulated robot sees: an anchor's object, or a new one."""

    position: tuple[float, float, float]
    extent: tuple[float, float, float]
    histogram: NDArray[np.float32]
    fsum: NDArray[np.float32]
    category: str
    synset: str
    color: str
    size: str
    source: str | None
    ident: int


def _of_anchor(a: Anchor) -> _Object:
    assert a.color_histogram is not None
    assert a.fsum is not None
    return _Object(
        a.position, a.extent, a.color_histogram, a.fsum, a.category, a.synset, a.color, a.size,
        a.symbol, -1,
    )  # fmt: skip


class NewObjects:
    """Never-seen grocery items (a space generated apart) to put into frames.

    An item is only put where no anchor of its description ``{class, colour, size}`` lies
    within :data:`TWIN_RADIUS_M`: there nothing could tell it from that anchor (a twin
    added in view is the scenarios' business, not the benchmark's).
    """

    def __init__(self, anchors: Sequence[Anchor], seed: int) -> None:
        self.pool = generate_anchors(2000, seed=seed + 1_000_003)
        by_desc: dict[tuple[str, str, str], list[tuple[float, float, float]]] = {}
        for a in anchors:
            by_desc.setdefault((a.category, a.color, a.size), []).append(a.position)
        self.trees = {d: cKDTree(np.array(p)) for d, p in by_desc.items()}
        self.ident = 0

    def make(self, position: tuple[float, float, float], rng: np.random.Generator) -> _Object:
        for _ in range(50):
            item = self.pool[int(rng.integers(len(self.pool)))]
            tree = self.trees.get((item.category, item.color, item.size))
            if tree is None or not tree.query_ball_point(position, TWIN_RADIUS_M):
                break
        self.ident += 1
        return replace(_of_anchor(item), position=position, source=None, ident=self.ident)


def _percept(o: _Object, categories: Sequence[str], rng: np.random.Generator) -> PerceptAttributes:
    pos = tuple(float(v) for v in np.asarray(o.position) + rng.normal(0, 0.01, 3))
    hist = np.clip(o.histogram + rng.normal(0, 0.002, COLOR_HIST_BINS), 0, None)
    fsum = np.clip(o.fsum + rng.normal(0, 0.03, FSUM_SHAPE), 0, 1)
    wrong = rng.random() < WRONG_TOP
    cat = categories[int(rng.integers(len(categories)))] if wrong else o.category
    top = (
        Classification(cat, f"{cat}.n.01", 0.7),
        Classification(o.category, o.synset, 0.15),
    )
    return PerceptAttributes(
        pos,  # type: ignore[arg-type]
        o.extent,
        (hist / hist.sum()).astype(np.float32),
        fsum.astype(np.float32),
        cat,
        f"{cat}.n.01",
        0.7,
        top,
        ColorName(o.color),
        SizeName(o.size),
    )


def _frame(objects: Sequence[_Object], t: float, categories: Sequence[str],
           rng: np.random.Generator) -> Frame:  # fmt: skip
    return Frame(
        t,
        [_percept(o, categories, rng) for o in objects],
        [o.color for o in objects],
        [o.size for o in objects],
        [o.source for o in objects],
        [o.ident for o in objects],
    )


def cold_frames(
    anchors: Sequence[Anchor], new: NewObjects, n: int, rng: np.random.Generator, t0: float
) -> list[Frame]:
    """Random anchors anywhere, new objects at random places of the space."""
    categories = sorted({a.category for a in anchors})
    positions = np.array([a.position for a in anchors])
    lo, hi = positions.min(axis=0), positions.max(axis=0)
    frames = []
    for k in range(n):
        picks = rng.choice(len(anchors), SEEN_PER_FRAME, replace=False)
        objects = [_of_anchor(anchors[int(i)]) for i in picks]
        for _ in range(NEW_PER_FRAME):
            where = tuple(float(v) for v in rng.uniform(lo, hi))
            objects.append(new.make(where, rng))  # type: ignore[arg-type]
        frames.append(_frame(objects, t0 + 0.1 * k, categories, rng))
    return frames


def warm_frames(
    anchors: Sequence[Anchor],
    new: NewObjects,
    tree: cKDTree,
    rng: np.random.Generator,
    t0: float,
    *,
    visits: int,
    per_visit: int,
) -> list[Frame]:
    """Visits of one place each: the same 15 anchors and 5 new objects for ``per_visit`` frames."""
    categories = sorted({a.category for a in anchors})
    frames = []
    for v in range(visits):
        centre = np.asarray(anchors[int(rng.integers(len(anchors)))].position)
        near = tree.query_ball_point(centre, VIEW_RADIUS_M)
        if len(near) < SEEN_PER_FRAME:
            _, near = tree.query(centre, k=SEEN_PER_FRAME)
        picks = rng.choice(np.asarray(near), SEEN_PER_FRAME, replace=False)
        objects = [_of_anchor(anchors[int(i)]) for i in picks]
        for _ in range(NEW_PER_FRAME):
            where = tuple(float(x) for x in centre + rng.uniform(-0.4, 0.4, 3) * (1, 1, 0.25))
            objects.append(new.make(where, rng))  # type: ignore[arg-type]
        for f in range(per_visit):
            frames.append(_frame(objects, t0 + 0.1 * (v * per_visit + f), categories, rng))
    return frames


async def run_warm(manager: AnchorManager, frames: Sequence[Frame]) -> dict[str, Any]:
    wall, cpu, frame_wall, pairs = [], [], [], []
    seen_right = seen_total = first_right = first_total = later_right = later_total = 0
    identity: dict[int, str | None] = {}
    for f in frames:
        t = time.perf_counter()
        report = await manager.process(f.percepts, f.t)
        frame_wall.append(time.perf_counter() - t)
        stats = manager.matcher.last_stats
        wall.append(stats.seconds)
        cpu.append(stats.cpu_seconds)
        pairs.append(stats.pairs)
        for o, src, ident in zip(report.outcomes, f.sources, f.objects, strict=True):
            if src is not None:  # a re-observation: its anchor
                seen_total += 1
                seen_right += o.action is Action.REACQUIRED and o.symbol == src
            elif ident not in identity:  # a new object's first sighting: a new anchor
                ok = o.action is Action.ACQUIRED
                identity[ident] = o.symbol if ok else None
                first_total += 1
                first_right += ok
            else:  # and afterwards that anchor
                later_total += 1
                later_right += identity[ident] is not None and o.symbol == identity[ident]
    right = seen_right + first_right + later_right
    total = seen_total + first_total + later_total
    return {
        "wall": wall,
        "cpu": cpu,
        "frame_wall": frame_wall,
        "pairs": pairs,
        "accuracy": right / max(total, 1),
        "reobserved_accuracy": seen_right / max(seen_total, 1),
        "new_acquired": first_right / max(first_total, 1),
        "new_followed": later_right / max(later_total, 1),
    }

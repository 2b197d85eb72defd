"""Appearance rules of frame matching: what colour, size and f-sum settle where position and
time do not (issue 11).

* :func:`by_appearance` re-acquires, among the pairs the model refused, an anchor that left
  the view lately and that the percept looks like, and nothing else does;
* :func:`alternatives` names the anchors an ambiguous decision may just as well be;
* :func:`heals` finds, for a percept re-acquiring an anchor acquired moments ago, the older
  anchor that left the view just before and that it looks like: the two are one object,
  whose return the first, partial view of it did not recognise.

Pure functions over the similarity vectors (Eqs 4.1-4.6, columns of
:data:`~anchoring.matching.features.FEATURES`) of a frame's scored pairs; no I/O.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from typing import TYPE_CHECKING, Final

import numpy as np
from numpy.typing import NDArray

from anchoring.matching.similarity import time_similarity

if TYPE_CHECKING:
    from anchoring.management.matcher import MatchConfig

# Colour, size and f-sum columns of FEATURES: what the sensor measures. Not the class: an
# anchor named after a wrong first CNN guess shares little of a percept's top-k (class
# similarity 0.05 for a bottle seen as a soap dispenser), and with it in the minimum a
# swapped object came back to its own anchor 91.8% of the time, without it 97.7% (tune
# split, docs/matching.md).
_APPEARANCE: Final = (1, 3, 5)
_TIME: Final = 4  # the time column of FEATURES (Eq 4.5)
_COLOR: Final = 1  # the colour column (Eq 4.2)


def _clear_best(
    p: NDArray[np.intp], looks: NDArray[np.float64], cfg: MatchConfig
) -> Iterator[tuple[int, int]]:
    """Per percept of ``p``, its best-looking pair, where it looks alike enough
    (``appearance_min``) and beats the next by ``appearance_margin``: ``(percept, pair)``."""
    for i in np.unique(p).tolist():
        mine = np.flatnonzero(p == i)
        order = mine[np.argsort(-looks[mine], kind="stable")]
        best = int(order[0])
        second = looks[order[1]] if len(order) > 1 else 0.0
        if looks[best] >= cfg.appearance_min and looks[best] - second >= cfg.appearance_margin:
            yield i, best


def by_appearance(
    has_match: NDArray[np.bool_],
    rejected: list[tuple[NDArray[np.intp], NDArray[np.int32], NDArray[np.float64]]],
    cfg: MatchConfig,
) -> tuple[NDArray[np.intp], NDArray[np.int32]] | None:
    """The (percept, slot) pairs re-acquired by appearance alone (``MatchConfig``), among
    the pairs the model refused; ``None`` when there are none."""
    p = np.concatenate([r[0] for r in rejected])
    slots = np.concatenate([r[1] for r in rejected])
    X = np.concatenate([r[2] for r in rejected])
    unmatched = ~has_match[p]
    if not unmatched.any():
        return None
    p, slots, X = p[unmatched], slots[unmatched], X[unmatched]
    looks = X[:, _APPEARANCE].min(axis=1)

    # Eq 4.5 of the thresholds, Eq 4.3 e^(-d): Δt in [stale_s, window], d <= radius
    def time_sim(dt: float) -> float:
        return time_similarity(0.0, dt, cfg.time_scale_s)

    stale = (X[:, 4] <= time_sim(cfg.stale_s)) & (X[:, 4] >= time_sim(cfg.appearance_window_s))
    stale &= X[:, 2] >= math.exp(-cfg.appearance_radius_m)
    out_p: list[int] = []
    out_s: list[int] = []
    for i, best in _clear_best(p, looks, cfg):
        if stale[best]:
            out_p.append(i)
            out_s.append(int(slots[best]))
    if not out_p:
        return None
    return np.asarray(out_p, dtype=np.intp), np.asarray(out_s, dtype=np.int32)


def alternatives(
    n: int,
    scored: list[tuple[NDArray[np.intp], NDArray[np.int32], NDArray[np.float64]]],
    chosen: Mapping[int, int],
    cfg: MatchConfig,
) -> dict[int, list[int]]:
    """The anchors (slots) each percept may just as well be, where continuity is broken.

    Position and time settle a percept that re-acquires an anchor seen a frame ago. They
    settle nothing when the anchor was unseen for ``stale_s`` or more, or when the percept
    is new: then any other candidate that looks as alike as the best one (colour, size and
    f-sum all at least ``appearance_min``, within ``appearance_margin`` of the best) is an
    alternative. For an acquisition, only anchors that left the view and that no other
    percept of the frame re-acquires count (a twin put down beside its look-alike in view is
    new for sure); for a re-acquisition after an absence, any look-alike does.
    """
    p = np.concatenate([b[0] for b in scored])
    slots = np.concatenate([b[1] for b in scored]).astype(np.int64)
    X = np.concatenate([b[2] for b in scored])
    stale_time = time_similarity(0.0, cfg.stale_s, cfg.time_scale_s)  # Eq 4.5
    stale = X[:, _TIME] <= stale_time
    own = np.full(n, -1, dtype=np.int64)
    for i, slot in chosen.items():
        own[i] = slot
    mine = slots == own[p]  # the pair of the percept's own decision
    # Vectorised over all pairs: a frame pays a few numpy calls, not a loop per percept.
    acquired = own[p] < 0
    back = np.zeros(n, dtype=bool)
    back[p[mine & stale]] = True  # re-acquired after an absence
    if not (acquired.any() or back.any()):
        return {}
    looks = X[:, _APPEARANCE].min(axis=1)
    alike = looks >= cfg.appearance_min
    free = ~np.isin(slots, own[own >= 0])
    eligible = np.where(acquired, stale & alike & free, back[p] & ~mine & alike)
    best = np.zeros(n)
    np.maximum.at(best, p[acquired & eligible], looks[acquired & eligible])
    best[p[mine]] = np.where(back[p[mine]], looks[mine], best[p[mine]])
    near = eligible & (looks >= best[p] - cfg.appearance_margin)
    out: dict[int, list[int]] = {}
    for i, slot in zip(p[near].tolist(), slots[near].tolist(), strict=True):
        out.setdefault(i, []).append(slot)
    return {i: sorted(set(v)) for i, v in out.items()}


def heals(
    scored: list[tuple[NDArray[np.intp], NDArray[np.int32], NDArray[np.float64]]],
    own: Mapping[int, int],
    born: Mapping[int, float],
    last_seen: Callable[[list[int]], list[float]],
    cfg: MatchConfig,
) -> dict[int, int]:
    """The older anchor (slot) each percept's young anchor is, where there is one.

    For a percept ``i`` in ``born`` (its anchor, slot ``own[i]``, was acquired at
    ``born[i]``), a candidate anchor qualifies when it was last seen before that (the two
    were never seen together) and at most ``appearance_window_s`` before, lies within
    ``appearance_radius_m``, and no percept of the frame has it. The best-looking one is
    the older anchor when its colour, size and f-sum similarities are all at least
    ``appearance_min`` and beat every other qualifying one's by ``appearance_margin``, and
    its colour similarity is at least ``heal_color_min``. An older anchor is given to one
    percept at most (the best-looking).

    Args:
        scored: the frame's scored pairs, ``(percepts, slots, similarity vectors)`` per batch.
        own: the slot each re-acquiring percept took.
        born: creation times of the young anchors, by percept.
        last_seen: last sighting of each slot of a list.
    """
    p = np.concatenate([b[0] for b in scored])
    slots = np.concatenate([b[1] for b in scored]).astype(np.int64)
    X = np.concatenate([b[2] for b in scored])
    # Eq 4.5: an older anchor was seen at most appearance_window_s before a young anchor
    # that is at most heal_window_s old; Eq 4.3 e^(-d): d <= radius
    recent = time_similarity(0.0, cfg.appearance_window_s + cfg.heal_window_s, cfg.time_scale_s)
    keep = (X[:, _TIME] >= recent) & (X[:, 2] >= math.exp(-cfg.appearance_radius_m))
    if not keep.any():
        return {}
    looks = X[:, _APPEARANCE].min(axis=1)
    # membership by a mask and a sorted search: np.isin's set-up costs more than these
    # few hundred pairs (heals runs in every frame with a young anchor)
    is_young = np.zeros(int(p.max()) + 1, np.bool_)
    is_young[[i for i in born if i < len(is_young)]] = True
    taken = np.sort(np.fromiter(own.values(), np.int64, len(own)))
    at = np.minimum(np.searchsorted(taken, slots), max(len(taken) - 1, 0))
    keep &= is_young[p] & ~(taken[at] == slots if len(taken) else np.zeros(len(p), np.bool_))
    # a pair looking less alike than this can neither win nor spoil a win by the margin
    keep &= looks >= cfg.appearance_min - cfg.appearance_margin
    if not (keep & (looks >= cfg.appearance_min) & (X[:, _COLOR] >= cfg.heal_color_min)).any():
        return {}  # the common case: nothing a young anchor could be (no Python below)
    p, slots, X, looks = p[keep], slots[keep], X[keep], looks[keep]
    seen = np.asarray(last_seen(slots.tolist()), dtype=np.float64)
    t0 = np.array([born[i] for i in p.tolist()])
    qualify = (seen < t0) & (t0 - seen <= cfg.appearance_window_s)
    p, slots, looks, color = p[qualify], slots[qualify], looks[qualify], X[qualify, _COLOR]
    best: dict[int, tuple[float, int]] = {}  # older slot -> (looks, percept)
    for i, first in _clear_best(p, looks, cfg):
        if color[first] >= cfg.heal_color_min:
            slot = int(slots[first])
            if slot not in best or looks[first] > best[slot][0]:
                best[slot] = (float(looks[first]), i)
    return {i: slot for slot, (_, i) in best.items()}

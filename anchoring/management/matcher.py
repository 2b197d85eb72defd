"""Frame matching: symbolic pre-filter, similarity vectors, learned classifier, global assignment.

For the percepts of one frame (§4.4, §5.1):

1. **Candidates** come from a symbolic query, relaxed level by level for the percepts that
   nothing matched yet (:class:`Level`): the exact description ``{top class, colour, size}``
   (plus the anchors right next to the percept, whatever their description), then any of
   the percept's top-k classes, then any size, then any colour, then any class of the same
   colour and size. Within a description, the nearest look-alikes come first and at most
   ``max_candidates`` are taken, so the cost follows the look-alikes, not the space. By
   default the relaxed levels are gathered in order into one second batch (each adding at
   most half the cap), which bounds a frame to two model calls. Each level is a few numpy
   calls for all percepts at once (:mod:`anchoring.management.prefilter`).
2. The **similarity vectors** (Eqs 4.1-4.6) of all (percept, candidate) pairs of a batch are
   computed in one vectorised call from cached attribute rows and scored by the **learned
   model** in one call.
3. A **global assignment** (Hungarian method, ``scipy.optimize.linear_sum_assignment``) over
   the accepted pairs maximises the summed decision values, so that two percepts never
   re-acquire the same anchor; percepts left without an anchor are acquired.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from anchoring.management.appearance import alternatives, by_appearance, heals
from anchoring.management.index import MatchIndex
from anchoring.management.prefilter import (
    FrameKeys,
    Level,
    StageConfig,
    Taken,
    stage_candidates,
)
from anchoring.matching.features import (
    Scratch,
    coded_percepts,
    coded_similarity_vectors,
    percept_classes,
)
from anchoring.matching.model import MatchModel
from anchoring.matching.similarity import TIME_SCALE_S
from anchoring.perception.percept import PerceptAttributes
from anchoring.store import AnchorIndex

__all__ = ["Assignment", "FrameMatcher", "Level", "MatchConfig", "MatchStats"]


@dataclass(frozen=True, slots=True)
class MatchConfig:
    """Settings of frame matching.

    Attributes:
        max_candidates: candidates per percept and level.
        top_k: class hypotheses of a percept used by the pre-filter.
        relaxed_classes: of these, the ones the any-size / any-colour levels look under.
        neighbours: anchors next to a percept added at the first level, and the radius in
            index cells (0.1 m by default) they are looked for in.
        levels: the relaxation levels tried, in order.
        batch_relaxed: score the candidates of all relaxed levels (gathered level by level,
            each adding at most half of ``max_candidates``) in one batch after the first
            level, instead of one batch per level: fewer model calls per frame.
        threshold: a pair is accepted when the model's decision value exceeds it.
        time_scale_s: τ of Eq 4.5.
    """

    max_candidates: int = 16
    top_k: int = 5
    relaxed_classes: int = 2
    neighbours: int = 8
    neighbour_cells: int = 1
    levels: tuple[Level, ...] = tuple(Level)
    batch_relaxed: bool = True
    threshold: float = 0.0
    time_scale_s: float = TIME_SCALE_S
    # Re-acquisition by appearance alone (issue 11: "appearance re-acquires what location
    # alone cannot"): a percept the model matched to nothing takes a candidate anchor last
    # seen between ``stale_s`` and ``appearance_window_s`` ago (it left the view lately, it
    # is not an anchor unseen for days) and at most ``appearance_radius_m`` away, when
    # their colour, size and f-sum similarities are all at least ``appearance_min`` and
    # beat every other candidate's by ``appearance_margin`` (a look-alike makes it
    # ambiguous: acquire). 0 turns it off. Tuned on the tune split (docs/matching.md).
    appearance_min: float = 0.5
    appearance_margin: float = 0.15
    appearance_radius_m: float = 2.0
    appearance_window_s: float = 300.0
    stale_s: float = 1.0
    # Healing (issue 11): an object that comes back half in view (at the image edge of a
    # moving camera, size similarity ~0.4) is refused and acquired anew, and then keeps the
    # new anchor, since position and time favour it. While the new anchor is at most
    # ``heal_window_s`` old, a percept of it that looks like an anchor which left the view
    # just before the new one appeared (the appearance rule above, with its thresholds)
    # re-acquires the old anchor and merges the new one into it. 0 turns it off. A partial
    # view changes the size and f-sum, hardly the colour histogram, while another object
    # put in the place mostly differs in colour: its colour similarity must reach
    # ``heal_color_min`` (0.75 keeps every right heal of the tune split and refuses the
    # wrong ones in `replaced`, at colour similarity 0.54 and 0.64; docs/matching.md).
    heal_window_s: float = 10.0
    heal_color_min: float = 0.75


@dataclass(frozen=True, slots=True)
class Assignment:
    """The decision for one percept.

    Attributes:
        percept: index of the percept in the frame.
        symbol: the anchor it re-acquires, ``None`` to acquire a new one.
        score: the model's decision value for the pair (0 for an acquisition).
        level: the pre-filter level the anchor was found at (-1 for an acquisition).
        alternatives: other anchors the percept may just as well be
            (:func:`~anchoring.management.appearance.alternatives`): empty when the decision
            is not ambiguous.
        absorbs: an anchor acquired moments ago that is the same object as ``symbol``
            (:func:`~anchoring.management.appearance.heals`): to be merged into it.
    """

    percept: int
    symbol: str | None
    score: float = 0.0
    level: int = -1
    alternatives: tuple[str, ...] = ()
    absorbs: str | None = None


@dataclass(slots=True)
class MatchStats:
    """Counters of one :meth:`FrameMatcher.match` call (for benchmarks and logs).

    Attributes:
        pairs: (percept, anchor) pairs scored.
        levels: scoring batches run.
        accepted: pairs the model accepted.
        rescued: percepts re-acquired by appearance alone (``MatchConfig.appearance_min``).
        healed: anchors acquired moments ago found to be an older one (``heal_window_s``).
        candidates: candidates found per (percept, level) looked at.
        seconds, cpu_seconds: wall and thread CPU time of the call.
    """

    pairs: int = 0
    levels: int = 0
    accepted: int = 0
    rescued: int = 0
    healed: int = 0
    candidates: list[int] = field(default_factory=list)
    seconds: float = 0.0
    cpu_seconds: float = 0.0


class FrameMatcher:
    """Matches the percepts of a frame against the working set (no I/O).

    One frame at a time: the matcher keeps scratch arrays between calls (the
    :class:`~anchoring.management.manager.AnchorManager` serialises its frames).

    Args:
        model: the learned match classifier.
        anchors: the store's index (anchors by symbol).
        index: the :class:`MatchIndex` kept in step with ``anchors``.
        config: matching settings.
    """

    def __init__(
        self,
        model: MatchModel,
        anchors: AnchorIndex,
        index: MatchIndex,
        config: MatchConfig | None = None,
    ) -> None:
        self.model = model
        self.anchors = anchors
        self.index = index
        self.config = config or MatchConfig()
        self.last_stats = MatchStats()
        self._marks = np.zeros(0, np.uint64)  # scratch of Taken, zero between frames
        self._scratch = Scratch()

    def _ranked(self, classes: Sequence[Mapping[str, float]]) -> list[list[str]]:
        k = self.config.top_k
        return [sorted(c, key=c.__getitem__, reverse=True)[:k] for c in classes]

    def _keys(
        self,
        points: NDArray[np.float64],
        ranked: Sequence[Sequence[str]],
        colors: Sequence[str],
        sizes: Sequence[str],
    ) -> FrameKeys:
        return FrameKeys.of(self.index, points, ranked, colors, sizes, top_k=self.config.top_k)

    def _stage_config(self, stage: Sequence[Level], limit: int | None = None) -> StageConfig:
        cfg = self.config
        if limit is not None:
            per_level = cap = limit
        else:
            # relaxed levels share one batch: each adds up to half the cap, in order
            cap = cfg.max_candidates
            per_level = cap if len(stage) == 1 else max(cap // 2, 1)
        return StageConfig(per_level, cap, cfg.relaxed_classes, cfg.neighbours, cfg.neighbour_cells)

    def _taken(self, n: int) -> Taken:
        cap = self.index.slot_capacity
        if len(self._marks) < cap:
            self._marks = np.zeros(cap, np.uint64)
        return Taken(self._marks, n)

    def candidates(
        self,
        percept: PerceptAttributes,
        level: Level,
        color: str,
        size: str,
        seen: set[str],
        *,
        ranked: Sequence[str] | None = None,
        limit: int | None = None,
    ) -> list[str]:
        """New candidate symbols (not in ``seen``, which is updated) for one level.

        ``ranked`` are the percept's class symbols, most probable first (default: from
        ``percept``); ``limit`` caps the candidates (default ``max_candidates``).
        """
        if ranked is None:
            ranked = self._ranked([percept_classes(percept)])[0]
        points = np.array([percept.position], dtype=np.float64)
        keys = self._keys(points, [ranked], [color], [size])
        taken = self._taken(1)
        try:
            known = [s for s in (self.index.slot(x) for x in seen) if s >= 0]
            taken.add(np.zeros(len(known), np.intp), np.array(known, np.int32))
            cap = self.config.max_candidates if limit is None else limit
            found = stage_candidates(
                self.index,
                keys,
                (level,),
                np.zeros(1, np.intp),
                self._stage_config((level,), cap),
                taken=taken,
            )
        finally:
            taken.release()
        out = self.index.symbols(found.slot.tolist())
        seen.update(out)
        return out

    def _stages(self) -> list[tuple[Level, ...]]:
        levels = list(self.config.levels)
        if not self.config.batch_relaxed or len(levels) <= 1:
            return [(lv,) for lv in levels]
        return [(levels[0],), tuple(levels[1:])]

    def match(
        self,
        percepts: Sequence[PerceptAttributes],
        t: float,
        colors: Sequence[str],
        sizes: Sequence[str],
    ) -> list[Assignment]:
        """Decide re-acquire or acquire for each percept of a frame perceived at ``t``.

        ``colors`` and ``sizes`` are the percepts' grounded predicates (one per percept).

        Returns:
            One :class:`Assignment` per percept, in percept order.
        """
        start, cpu = time.perf_counter(), time.thread_time()
        n = len(percepts)
        stats = MatchStats()
        self.last_stats = stats
        if n == 0:
            return []
        cfg = self.config
        index = self.index
        coded, ranked = coded_percepts(percepts, t, index.class_vocab)
        keys = self._keys(coded.positions, ranked, colors, sizes)
        has_match = np.zeros(n, dtype=bool)
        acc_p: list[NDArray[np.intp]] = []
        acc_s: list[NDArray[np.int32]] = []
        acc_score: list[NDArray[np.float64]] = []
        acc_level: list[NDArray[np.int64]] = []
        rejected: list[tuple[NDArray[np.intp], NDArray[np.int32], NDArray[np.float64]]] = []
        scored: list[tuple[NDArray[np.intp], NDArray[np.int32], NDArray[np.float64]]] = []
        taken = self._taken(n)
        try:
            for stage in self._stages():
                pending = np.flatnonzero(~has_match)
                if not len(pending):
                    break
                found = stage_candidates(
                    index,
                    keys,
                    stage,
                    pending,
                    self._stage_config(stage),
                    taken=taken,
                    counts=stats.candidates,
                )
                stats.levels += 1
                p, slots = found.percept, found.slot
                if not len(p):
                    continue
                rows = index.rows_of(slots)
                X = coded_similarity_vectors(
                    coded,
                    p,
                    index.row_block(),
                    rows,
                    time_scale_s=cfg.time_scale_s,
                    scratch=self._scratch,
                )
                scores = np.asarray(self.model.decision_function(X), dtype=np.float64)
                scored.append((p, slots, X))
                stats.pairs += len(p)
                ok = scores > cfg.threshold
                if ok.any():
                    acc_p.append(p[ok])
                    acc_s.append(slots[ok])
                    acc_score.append(scores[ok])
                    acc_level.append(found.level[ok])
                    has_match[p[ok]] = True
                if cfg.appearance_min > 0 and not ok.all():
                    rejected.append((p[~ok], slots[~ok], X[~ok]))
        finally:
            taken.release()
        if rejected:
            rescued = by_appearance(has_match, rejected, cfg)
            if rescued is not None:
                rp, rs = rescued
                acc_p.append(rp)
                acc_s.append(rs)
                # below any pair the model accepted: they win a contested anchor
                acc_score.append(np.full(len(rp), 1e-6))
                acc_level.append(np.full(len(rp), len(cfg.levels), dtype=np.int64))
                stats.rescued = len(rp)
        out = self._assign(n, stats, p=acc_p, slots=acc_s, scores=acc_score, levels=acc_level)
        if scored and cfg.appearance_min > 0:
            out = self._with_alternatives(out, scored)
            if cfg.heal_window_s > 0:
                out = self._healed(out, scored, t, stats)
        stats.seconds = time.perf_counter() - start
        stats.cpu_seconds = time.thread_time() - cpu
        return out

    def _with_alternatives(
        self,
        out: list[Assignment],
        scored: list[tuple[NDArray[np.intp], NDArray[np.int32], NDArray[np.float64]]],
    ) -> list[Assignment]:
        chosen = {a.percept: a.symbol for a in out if a.symbol is not None}
        slot_of = {i: self.index.slot(sym) for i, sym in chosen.items()}
        found = alternatives(len(out), scored, slot_of, self.config)
        if not found:
            return out
        return [
            replace(a, alternatives=tuple(self.index.symbols(found[a.percept])))
            if a.percept in found
            else a
            for a in out
        ]

    def _healed(
        self,
        out: list[Assignment],
        scored: list[tuple[NDArray[np.intp], NDArray[np.int32], NDArray[np.float64]]],
        t: float,
        stats: MatchStats,
    ) -> list[Assignment]:
        get = self.anchors.get
        born: dict[int, float] = {}  # percept -> creation time of its young anchor
        for a in out:
            anchor = get(a.symbol) if a.symbol is not None else None
            if anchor is not None and t - anchor.created <= self.config.heal_window_s:
                born[a.percept] = anchor.created
        if not born:
            return out
        own = {a.percept: self.index.slot(a.symbol) for a in out if a.symbol is not None}

        def last_seen(slots: list[int]) -> list[float]:
            return [
                x.last_seen if (x := get(sym)) is not None else math.inf
                for sym in self.index.symbols(slots)
            ]

        found = heals(scored, own, born, last_seen, self.config)
        if not found:
            return out
        stats.healed = len(found)
        older = dict(zip(found, self.index.symbols(list(found.values())), strict=True))
        return [
            replace(a, symbol=older[a.percept], absorbs=a.symbol) if a.percept in older else a
            for a in out
        ]

    def _assign(
        self,
        n: int,
        stats: MatchStats,
        *,
        p: list[NDArray[np.intp]],
        slots: list[NDArray[np.int32]],
        scores: list[NDArray[np.float64]],
        levels: list[NDArray[np.int64]],
    ) -> list[Assignment]:
        """The global assignment over the accepted pairs (given batch by batch)."""
        if not p:
            return [Assignment(i, None) for i in range(n)]
        pp, ss = np.concatenate(p), np.concatenate(slots)
        sc, lv = np.concatenate(scores), np.concatenate(levels)
        stats.accepted = len(pp)
        chosen: dict[int, Assignment] = {}
        while len(pp):
            best = _best_pairs(n, pp, ss, sc)
            # the index follows the store's acknowledged writes, but an anchor merged away
            # or deleted since cannot be re-acquired: drop it and assign again
            symbols = self.index.symbols(ss[best].tolist())
            get = self.anchors.get
            gone = [
                int(ss[k])
                for k, sym in zip(best.tolist(), symbols, strict=True)
                if (a := get(sym)) is None or a.symbol != sym
            ]
            if gone:
                keep = ~np.isin(ss, gone)
                pp, ss, sc, lv = pp[keep], ss[keep], sc[keep], lv[keep]
                stats.accepted = len(pp)
                continue
            for i, sym, score, level in zip(
                pp[best].tolist(), symbols, sc[best].tolist(), lv[best].tolist(), strict=True
            ):
                chosen[i] = Assignment(i, sym, score, level)
            break
        return [chosen.get(i) or Assignment(i, None) for i in range(n)]


def _best_pairs(
    n: int, p: NDArray[np.intp], slots: NDArray[np.int32], scores: NDArray[np.float64]
) -> NDArray[np.intp]:
    """Indices of the pairs of a maximum-sum assignment (each percept and anchor at most once).

    Pairs are unique. When no anchor is wanted by two percepts, each percept takes its best;
    otherwise the Hungarian method decides (ties broken by slot order).
    """
    order = np.argsort(slots, kind="stable")
    s = slots[order]
    new = np.empty(len(s), np.bool_)
    new[:1] = True
    np.not_equal(s[1:], s[:-1], out=new[1:])
    if new.all():  # no anchor wanted twice: each percept takes its best
        by = np.lexsort((-scores, p))
        first = np.empty(len(by), np.bool_)
        first[:1] = True
        np.not_equal(p[by][1:], p[by][:-1], out=first[1:])
        out: NDArray[np.intp] = by[first]
        return out
    col = np.empty(len(s), np.intp)
    col[order] = np.cumsum(new) - 1
    n_cols = int(col.max()) + 1
    cost: NDArray[np.float64] = np.zeros((n, n_cols))
    # maximise the summed decision values; an unaccepted pair costs 0 (= no pair)
    cost[p, col] = -np.maximum(scores, 1e-9)
    ri, ci = linear_sum_assignment(cost)
    code = p * n_cols + col
    by_code = np.argsort(code)
    want = ri * n_cols + ci
    at = np.minimum(np.searchsorted(code[by_code], want), len(code) - 1)
    k = by_code[at]
    found: NDArray[np.intp] = k[code[k] == want]
    return found

"""Anchor management: acquire, re-acquire, track and merge, one batched store write per frame.

:class:`AnchorManager` turns each frame of percepts into anchor-space changes (§4.4):

* **re-acquire**: a percept matched to an anchor (:class:`FrameMatcher`) updates the
  anchor's volatile attributes, appends an observation with its time to the history and
  accumulates the static ones (:func:`~anchoring.management.state.reacquire`);
* **acquire**: a percept that matches nothing becomes a new anchor whose symbol is made from
  its class by ``allocate_symbols`` (``cup-4``; unique across restarts and processes);
* **track**: active anchors that were not perceived get the estimates of the
  :class:`~anchoring.management.tracking.Tracker` (issue 7), if one is plugged in;
* **merge**: :meth:`AnchorManager.merge` joins anchors found to be one object; the old
  symbols stay valid.

All creates and updates of a frame go to the store in one ``apply(WriteBatch)``. Frames are
processed one at a time, in the order they are given.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import heapq
import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from anchoring.errors import AnchorNotFoundError, InvalidAnchorError
from anchoring.grounding.size import VolumeStats, ground_size
from anchoring.management.index import MatchIndex
from anchoring.management.matcher import FrameMatcher, MatchConfig
from anchoring.management.space import AnchorSpace
from anchoring.management.state import UNKNOWN_CATEGORY, acquire, percept_hypotheses, reacquire
from anchoring.management.tracking import NullTracker, Tracker, TrackEstimate, TrackFrame
from anchoring.matching.model import MatchModel, load_default_model
from anchoring.model import Anchor, AnchorState, Observation, normalize_category
from anchoring.perception.percept import PerceptAttributes
from anchoring.store import AnchorChange, WriteBatch

log = logging.getLogger(__name__)
_RECENT_AT_START = 256


class Action(StrEnum):
    ACQUIRED = "acquired"
    REACQUIRED = "reacquired"


@dataclass(frozen=True, slots=True)
class ManagerConfig:
    """Settings of anchor management.

    Attributes:
        match: frame-matching settings.
        history_limit: observations kept per anchor (default: the store's setting, else 64).
        memory: observations the running means of static attributes average over.
        active_window_s: anchors observed this recently (or tracked) are handed to the
            tracker when not perceived.
    """

    match: MatchConfig = field(default_factory=MatchConfig)
    history_limit: int | None = None
    memory: int = 20
    active_window_s: float = 30.0


@dataclass(frozen=True, slots=True)
class PerceptOutcome:
    """What became of one percept."""

    percept: int
    symbol: str
    action: Action
    score: float = 0.0
    level: int = -1
    alternatives: tuple[str, ...] = ()  # other anchors it may just as well be (ambiguous)
    absorbed: str | None = None  # a young anchor found to be ``symbol``, merged into it


@dataclass(frozen=True, slots=True, eq=False)
class FrameReport:
    """The result of one frame.

    Attributes:
        t: the frame's time.
        outcomes: one per percept, in percept order.
        tracked, lost: anchors the tracker estimated / declared lost.
        changes: what the store applied.
        match_s, write_s: seconds spent matching (incl. tracking) and writing.
    """

    t: float
    outcomes: tuple[PerceptOutcome, ...]
    tracked: tuple[str, ...] = ()
    lost: tuple[str, ...] = ()
    changes: tuple[AnchorChange, ...] = ()
    match_s: float = 0.0
    write_s: float = 0.0

    @property
    def acquired(self) -> list[str]:
        return [o.symbol for o in self.outcomes if o.action is Action.ACQUIRED]

    @property
    def reacquired(self) -> list[str]:
        return [o.symbol for o in self.outcomes if o.action is Action.REACQUIRED]


class AnchorManager:
    """Bottom-up anchoring of percept frames into an :class:`AnchorSpace`.

    Args:
        space: the anchor store (or a :class:`~anchoring.management.space.MemorySpace`).
        model: the match classifier; default: the shipped model.
        config: settings.
        tracker: estimates unperceived anchors (default: none).

    Raises:
        MatchModelError: no model was given and the shipped one cannot be loaded.
    """

    def __init__(
        self,
        space: AnchorSpace,
        model: MatchModel | None = None,
        *,
        config: ManagerConfig | None = None,
        tracker: Tracker | None = None,
    ) -> None:
        self.space = space
        self.config = config or ManagerConfig()
        self.model = model if model is not None else load_default_model()
        self.tracker: Tracker = tracker if tracker is not None else NullTracker()
        self.index = MatchIndex()
        self.matcher = FrameMatcher(self.model, space.index, self.index, self.config.match)
        self._active: dict[str, float] = {}
        self._lock = asyncio.Lock()
        self._color_grounder: Any = None
        self._rebuild()
        space.add_listener(self.index)

    def close(self) -> None:
        """Stop following the anchor space."""
        with contextlib.suppress(ValueError):
            self.space.remove_listener(self.index)

    @property
    def history_limit(self) -> int:
        if self.config.history_limit is not None:
            return self.config.history_limit
        return self.space.history_limit

    def _rebuild(self) -> None:
        index = self.space.index
        self.index.rebuild(index)
        self.matcher.anchors = index
        tracked = {a.symbol: a.last_seen for a in index if a.state is AnchorState.TRACKED}
        recent = heapq.nlargest(_RECENT_AT_START, index, key=lambda a: a.last_seen)
        self._active = {**{a.symbol: a.last_seen for a in recent}, **tracked}

    # -- grounding of percepts without symbols -------------------------------------------------

    def predicates(self, p: PerceptAttributes) -> tuple[str, str]:
        """The colour and size predicates of a percept, as the pre-filter looks it up."""
        return self._color(p), self._size(p)

    def _color(self, p: PerceptAttributes) -> str:
        if p.color is not None:
            return p.color.value
        if self._color_grounder is None:
            from anchoring.grounding.color import default_color_grounder

            self._color_grounder = default_color_grounder()
        return str(self._color_grounder.ground_histogram(p.color_histogram).value)

    def _size(self, p: PerceptAttributes) -> str:
        if p.size is not None:
            return p.size.value
        stats = self.space.index.volume_statistics()
        source = stats if stats.count >= 10 else VolumeStats.prior()
        return ground_size(p.volume, source).value

    # -- frames ----------------------------------------------------------------------------

    async def process(
        self, percepts: Sequence[PerceptAttributes], t: float, *, partition: str = ""
    ) -> FrameReport:
        """Anchor the percepts of one frame perceived at ``t`` (seconds since the epoch).

        A frame of a ``partition`` (room, house, robot) is committed only if it is newer
        than the partition's last frame, and only while no other process holds the
        partition's lease.

        Raises:
            StoreUnavailableError: the anchor space cannot be written; the frame's changes
                were not applied (matching state is unchanged, the frame may be retried).
            StoreWriteError: the anchor space refused the write.
            DuplicateFrameError: the partition has a frame as new as ``t`` already.
            PartitionLeaseError: another process anchors the partition.
        """
        async with self._lock:
            return await self._process(list(percepts), t, partition)

    async def _process(
        self, percepts: list[PerceptAttributes], t: float, partition: str
    ) -> FrameReport:
        start = time.perf_counter()
        if self.index.source is not self.space.index:  # the store reloaded its working set
            self._rebuild()
        colors = [self._color(p) for p in percepts]
        sizes = [self._size(p) for p in percepts]
        assignments = self.matcher.match(percepts, t, colors, sizes)
        limit = self.history_limit
        anchors = self.space.index
        observed: dict[str, Anchor] = {}
        batch = WriteBatch(partition=partition, frame=t if partition else None)
        outcomes: list[PerceptOutcome | None] = [None] * len(percepts)
        new: list[int] = []
        maybe = {a.percept: a.alternatives for a in assignments if a.alternatives}
        heal: dict[str, int] = {}  # young anchor -> the percept that found its older one
        for a in assignments:
            old = anchors.get(a.symbol) if a.symbol is not None else None
            if old is None:
                new.append(a.percept)
                continue
            redo = self._reacquisition(percepts[a.percept], t, colors[a.percept], sizes[a.percept])
            anchor = redo(old)
            observed[anchor.symbol] = anchor
            # A merge or another process's commit may replace the anchor before this frame
            # commits: the re-acquisition is then re-applied on its new state.
            batch.update(anchor, rebase=redo)
            outcomes[a.percept] = PerceptOutcome(
                a.percept,
                anchor.symbol,
                Action.REACQUIRED,
                a.score,
                a.level,
                a.alternatives,
                a.absorbs,
            )
            if a.absorbs is not None:
                heal[a.absorbs] = a.percept
                self._active.pop(a.absorbs, None)  # not tracked: merged after the frame
        acquired: set[str] = set()
        if new:
            by_category: dict[str, list[int]] = {}
            for i in new:
                by_category.setdefault(self._category(percepts[i]), []).append(i)
            for category, members in by_category.items():
                symbols = await self.space.allocate_symbols(category, len(members))
                for i, symbol in zip(members, symbols, strict=True):
                    anchor = acquire(
                        symbol, percepts[i], t, color=colors[i], size=sizes[i], history_limit=limit
                    )
                    observed[symbol] = anchor
                    acquired.add(symbol)
                    batch.create(anchor)
                    outcomes[i] = PerceptOutcome(
                        i, symbol, Action.ACQUIRED, alternatives=maybe.get(i, ())
                    )
        tracked, lost = self._track(t, observed, acquired, batch)
        match_s = time.perf_counter() - start
        changes = await self.space.apply(batch)
        for young, i in heal.items():
            done = outcomes[i]
            assert done is not None
            healed = await self._heal(done.symbol, young)
            if healed:
                changes.extend(healed)
            else:
                outcomes[i] = dataclasses.replace(done, absorbed=None)
        for symbol in observed:
            self._active[symbol] = t
        for symbol in lost:
            self._active.pop(symbol, None)
        write_s = time.perf_counter() - start - match_s
        return FrameReport(
            t,
            tuple(o for o in outcomes if o is not None),
            tuple(tracked),
            tuple(lost),
            tuple(changes),
            match_s,
            write_s,
        )

    async def _heal(self, older: str, young: str) -> list[AnchorChange]:
        """Merge ``young`` into ``older`` (the frame re-acquired it already); the changes.

        Another writer may have deleted or merged either meanwhile: then there is nothing
        to heal, and the frame stands as committed.
        """
        try:
            changes = await self.space.merge_changes(older, [young])
        except (AnchorNotFoundError, InvalidAnchorError) as exc:
            log.info("not healing %s into %s: %s", young, older, exc)
            return []
        log.debug("healed %s into %s", young, older)
        return changes

    def _reacquisition(
        self, percept: PerceptAttributes, t: float, color: str, size: str
    ) -> Callable[[Anchor], Anchor]:
        """The re-acquisition of an anchor by ``percept``, as a function of the anchor's
        state (so that it can be re-applied on a newer one)."""
        limit, memory = self.history_limit, self.config.memory

        def redo(anchor: Anchor) -> Anchor:
            new = reacquire(
                anchor, percept, t, color=color, size=size, history_limit=limit, memory=memory
            )
            if new.tracking is not None:  # perceived again: the tracker's beliefs end
                new = new.replace(tracking=None)
            return new

        return redo

    @staticmethod
    def _category(p: PerceptAttributes) -> str:
        probs, _ = percept_hypotheses(p)
        if not probs:
            return UNKNOWN_CATEGORY
        return normalize_category(max(probs, key=probs.__getitem__))

    def _track(
        self, t: float, observed: dict[str, Anchor], acquired: set[str], batch: WriteBatch
    ) -> tuple[list[str], list[str]]:
        anchors = self.space.index
        window = self.config.active_window_s
        unobserved: list[Anchor] = []
        for symbol, seen in list(self._active.items()):
            if symbol in observed:
                continue
            anchor = anchors.get(symbol)
            if anchor is None or anchor.symbol != symbol or anchor.state is AnchorState.LOST:
                del self._active[symbol]  # deleted, merged away or lost
                continue
            if anchor.state is not AnchorState.TRACKED and t - seen > window:
                del self._active[symbol]
                continue
            unobserved.append(anchor)
        if not unobserved and isinstance(self.tracker, NullTracker):
            return [], []
        estimates = self.tracker.track(
            TrackFrame(t, dict(observed), tuple(unobserved), frozenset(acquired))
        )
        by_symbol = {a.symbol: a for a in unobserved}
        tracked: list[str] = []
        lost: list[str] = []
        for est in estimates:
            anchor = by_symbol.pop(est.symbol, None)
            if anchor is None:
                log.warning("tracker estimated %r, which is not an unobserved anchor", est.symbol)
                continue
            batch.update(
                self._tracked(anchor, est, t),
                rebase=lambda current, est=est: self._tracked(current, est, t),  # type: ignore[misc]
            )
            (lost if est.state is AnchorState.LOST else tracked).append(est.symbol)
        return tracked, lost

    def _tracked(self, anchor: Anchor, est: TrackEstimate, t: float) -> Anchor:
        state = AnchorState.LOST if est.state is AnchorState.LOST else AnchorState.TRACKED
        position = est.position if est.position is not None else anchor.position
        obs = Observation(t, position, state, None, anchor.location)
        return anchor.observe(obs, history_limit=self.history_limit, tracking=est.belief)

    # -- merge -----------------------------------------------------------------------------

    async def merge(self, keep: str, absorbed: Sequence[str]) -> Anchor:
        """Merge ``absorbed`` into ``keep``; their symbols stay valid as aliases.

        Raises:
            AnchorNotFoundError: a symbol does not exist.
            InvalidAnchorError: ``keep`` is among ``absorbed``.
            StoreUnavailableError: the anchor space cannot be written.
        """
        async with self._lock:
            merged = await self.space.merge(keep, absorbed)
            for symbol in absorbed:
                self._active.pop(symbol, None)
            return merged

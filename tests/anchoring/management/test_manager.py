"""Anchor management on the real store (FerretDB) with the shipped match model."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pytest

from anchoring.anchor_state import Relation, TrackingBelief, TrackingHypothesis
from anchoring.errors import AnchorNotFoundError
from anchoring.management import (
    Action,
    AnchorManager,
    Level,
    ManagerConfig,
    MatchConfig,
    MemorySpace,
    TrackEstimate,
    TrackFrame,
)
from anchoring.matching.metrics import sequence_scores
from anchoring.model import AnchorState, symbol_number
from anchoring.perception.percept import PerceptAttributes
from anchoring.sim.scenarios import build, run_scenario
from anchoring.store import AnchorChange, AnchorStore

pytestmark = pytest.mark.anyio

P = Callable[..., PerceptAttributes]


class Writes:
    """Counts the store's acknowledged writes (one listener call per ``apply``)."""

    def __init__(self) -> None:
        self.calls: list[Sequence[AnchorChange]] = []

    def __call__(self, changes: Sequence[AnchorChange]) -> None:
        self.calls.append(changes)


async def test_acquire_then_reacquire_with_one_write_per_frame(
    store: AnchorStore, percept: P
) -> None:
    writes = Writes()
    store.add_listener(writes)
    manager = AnchorManager(store)
    t0 = 1_700_000_000.0
    first = await manager.process(
        [percept("coffee_mug", (0.0, 0.0, 0.8)), percept("apple", (0.3, 0.1, 0.8), color="green")],
        t0,
    )
    assert [o.action for o in first.outcomes] == [Action.ACQUIRED, Action.ACQUIRED]
    mug, apple = (o.symbol for o in first.outcomes)
    assert symbol_number(mug)[0] == "coffee_mug"
    assert symbol_number(apple)[0] == "apple"
    for k in range(1, 4):
        report = await manager.process(
            [
                percept("apple", (0.3, 0.1 + 0.005 * k, 0.8), color="green"),
                percept("coffee_mug", (0.002 * k, 0.0, 0.8)),
            ],
            t0 + 0.2 * k,
        )
        assert [(o.symbol, o.action) for o in report.outcomes] == [
            (apple, Action.REACQUIRED),
            (mug, Action.REACQUIRED),
        ]
    assert len(writes.calls) == 4  # one batched write per frame
    anchor = store.index.get(apple)
    assert anchor is not None
    assert [o.t for o in anchor.history] == pytest.approx([t0 + 0.2 * k for k in range(4)])
    assert anchor.position == pytest.approx((0.3, 0.115, 0.8))
    stored = await store.fetch(apple)  # MongoDB has what the index has
    assert len(stored.history) == 4
    assert stored.last_seen == pytest.approx(t0 + 0.6)


async def test_two_percepts_never_reacquire_the_same_anchor(store: AnchorStore, percept: P) -> None:
    manager = AnchorManager(store)
    t0 = 1_700_000_000.0
    (only,) = (await manager.process([percept("cup", (0.0, 0.0, 0.8), color="blue")], t0)).outcomes
    # the twin appears next to it while it is in view
    report = await manager.process(
        [
            percept("cup", (0.18, 0.0, 0.8), color="blue"),
            percept("cup", (0.001, 0.0, 0.8), color="blue"),
        ],
        t0 + 0.2,
    )
    assert [(o.action, o.symbol == only.symbol) for o in report.outcomes] == [
        (Action.ACQUIRED, False),
        (Action.REACQUIRED, True),
    ]
    # two percepts right on top of one anchor: one re-acquires it, the other is new
    report = await manager.process(
        [
            percept("cup", (0.002, 0.0, 0.8), color="blue"),
            percept("cup", (0.003, 0.0, 0.8), color="blue"),
            percept("cup", (0.18, 0.0, 0.8), color="blue"),
        ],
        t0 + 0.4,
    )
    symbols = [o.symbol for o in report.outcomes]
    assert len(set(symbols)) == 3
    assert sorted(o.action for o in report.outcomes).count(Action.REACQUIRED) == 2


@pytest.mark.parametrize(
    ("change", "level"),
    [
        # the CNN ranks the anchor's class second
        ({"top": [("cup", 0.5), ("coffee_mug", 0.45)]}, Level.CLASSES),
        # a partial view: the size predicate changes
        ({"size": "tiny"}, Level.ANY_SIZE),
        # new light: the colour predicate changes
        ({"color": "yellow", "spread": 0.1}, Level.ANY_COLOR),
    ],
)  # fmt: skip
async def test_the_prefilter_relaxes_step_by_step(percept: P, change: dict, level: Level) -> None:
    # without the spatial neighbours, only the symbolic levels can find the anchor
    config = ManagerConfig(match=MatchConfig(neighbours=0))
    manager = AnchorManager(MemorySpace(), config=config)
    t0 = 1_700_000_000.0
    (mug,) = (await manager.process([percept("coffee_mug", (0.0, 0.0, 0.8))], t0)).outcomes
    await manager.process([percept("apple", (0.9, 0.9, 0.8), color="green")], t0 + 0.2)
    # seen again in the next frames (later, another colour at its place is another object:
    # the replaced scenario family)
    report = await manager.process([percept("coffee_mug", (0.01, 0.0, 0.8), **change)], t0 + 0.4)
    (out,) = report.outcomes
    assert out.action is Action.REACQUIRED
    assert out.symbol == mug.symbol
    assert out.level == level


async def test_symbols_stay_unique_across_restarts_and_the_index_follows(
    store: AnchorStore, reopen: Callable[[], AnchorStore], percept: P
) -> None:
    manager = AnchorManager(store)
    t0 = 1_700_000_000.0
    first = await manager.process([percept("apple", (0.0, 0.0, 0.8), color="green")], t0)
    async with reopen() as again:
        manager2 = AnchorManager(again)
        report = await manager2.process(
            [
                percept("apple", (0.0, 0.0, 0.8), color="green"),
                percept("apple", (0.5, 0.0, 0.8), color="green"),
            ],
            t0 + 0.2,
        )
        acquired = report.acquired
        assert report.reacquired == [first.outcomes[0].symbol]
        assert len(acquired) == 1
        assert symbol_number(acquired[0])[1] > symbol_number(first.outcomes[0].symbol)[1]
        await again.open()  # the store reloads its working set: the manager rebuilds
        report = await manager2.process(
            [percept("apple", (0.5, 0.0, 0.8), color="green")], t0 + 0.4
        )
        assert report.reacquired == acquired


async def test_merge_keeps_the_old_ids(store: AnchorStore, percept: P) -> None:
    manager = AnchorManager(store)
    t0 = 1_700_000_000.0
    a = (await manager.process([percept("cup", (0.0, 0.0, 0.8), color="blue")], t0)).acquired
    b = (await manager.process([percept("cup", (0.8, 0.0, 0.8), color="blue")], t0 + 0.2)
         ).acquired  # fmt: skip
    merged = await manager.merge(a[0], b)
    assert b[0] in merged.merged
    assert store.index.get(b[0]) is merged
    with pytest.raises(AnchorNotFoundError):
        await manager.merge(a[0], ["cup-999"])
    report = await manager.process([percept("cup", (0.0, 0.0, 0.8), color="blue")], t0 + 0.4)
    assert report.reacquired == a
    keeper = store.index.get(b[0])  # the old symbol still names the (updated) keeper
    assert keeper is not None
    assert keeper.symbol == a[0]
    assert keeper.last_seen == t0 + 0.4


class ScriptedTracker:
    """Tracks every unobserved anchor 1 cm further along x; declares one lost."""

    def __init__(self, lose: str | None = None) -> None:
        self.frames: list[TrackFrame] = []
        self.lose = lose

    def track(self, frame: TrackFrame) -> list[TrackEstimate]:
        self.frames.append(frame)
        out = []
        for a in frame.unobserved:
            if a.symbol == self.lose:
                out.append(TrackEstimate(a.symbol, AnchorState.LOST))
                continue
            x, y, z = a.position
            behind = TrackingHypothesis(Relation.BEHIND, "box-1", 0.7, 0.02, False, (x, y, z))
            belief = TrackingBelief(a.last_seen, frame.t, 0.9, (behind,))
            out.append(TrackEstimate(a.symbol, AnchorState.TRACKED, (x + 0.01, y, z), belief))
        return out


async def test_unperceived_anchors_are_tracked_through_the_hook(
    store: AnchorStore, percept: P
) -> None:
    writes = Writes()
    store.add_listener(writes)
    tracker = ScriptedTracker()
    manager = AnchorManager(store, tracker=tracker)
    t0 = 1_700_000_000.0
    report = await manager.process(
        [
            percept("apple", (0.0, 0.0, 0.8), color="green"),
            percept("cup", (0.5, 0.0, 0.8), color="blue"),
        ],
        t0,
    )
    apple, cup = (o.symbol for o in report.outcomes)
    assert tracker.frames[-1].acquired == {apple, cup}
    assert not tracker.frames[-1].unobserved
    for k in (1, 2):
        report = await manager.process(
            [percept("cup", (0.5, 0.0, 0.8), color="blue")], t0 + 0.2 * k
        )
        assert report.tracked == (apple,)
    frame = tracker.frames[-1]
    assert [a.symbol for a in frame.unobserved] == [apple]
    assert set(frame.observed) == {cup}
    tracked = store.index.get(apple)
    assert tracked is not None
    assert tracked.state is AnchorState.TRACKED
    assert tracked.position == pytest.approx((0.02, 0.0, 0.8))
    assert tracked.tracking is not None
    assert tracked.tracking.hypotheses[0].of == "box-1"
    assert not tracked.extra
    assert tracked.last_seen == t0
    assert tracked.history[-1].state is AnchorState.TRACKED
    assert len(writes.calls) == 3  # tracked updates go in the frame's one write
    stored = await store.fetch(apple)
    assert stored.state is AnchorState.TRACKED
    assert stored.tracking == tracked.tracking
    assert stored.matching == tracked.matching is not None
    # seen again next to the tracked position: re-acquired, beliefs cleared
    report = await manager.process(
        [
            percept("apple", (0.021, 0.0, 0.8), color="green"),
            percept("cup", (0.5, 0.0, 0.8), color="blue"),
        ],
        t0 + 0.6,
    )
    assert report.reacquired == [apple, cup]
    back = store.index.get(apple)
    assert back is not None
    assert back.state is AnchorState.OBSERVED
    assert back.tracking is None


async def test_lost_anchors_leave_the_active_set(percept: P) -> None:
    space = MemorySpace()
    first = AnchorManager(space)
    t0 = 1_700_000_000.0
    (apple,) = (await first.process([percept("apple", color="green")], t0)).acquired
    tracker = ScriptedTracker(lose=apple)
    manager = AnchorManager(space, tracker=tracker)
    report = await manager.process([], t0 + 0.2)
    assert report.lost == (apple,)
    lost = space.index.get(apple)
    assert lost is not None
    assert lost.state is AnchorState.LOST
    await manager.process([], t0 + 0.4)
    assert tracker.frames[-1].unobserved == ()


async def test_a_scenario_is_anchored_with_the_true_identities() -> None:
    frames = list(run_scenario(build("twins", 100), seed=100))
    manager = AnchorManager(MemorySpace())
    per_frame = []
    for f in frames:
        report = await manager.process(f.percepts, f.t)
        per_frame.append(
            [(oid, o.symbol) for oid, o in zip(f.labels, report.outcomes, strict=True)]
        )
    scores = sequence_scores(per_frame)
    assert scores.objects == len({oid for f in frames for oid in f.labels if oid})
    assert scores.anchors == scores.objects
    assert (scores.id_switches, scores.false_acquisitions, scores.idf1) == (0, 0, 1.0)
    assert np.mean([len(f.percepts) for f in frames]) > 2

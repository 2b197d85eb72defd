"""The working set's commit rules, on in-memory logs (pure logic: no database)."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from anchoring.errors import (
    AnchorNotFoundError,
    ConflictError,
    DuplicateFrameError,
    DuplicateSymbolError,
    PartitionLeaseError,
    StoreUnavailableError,
)
from anchoring.management import MemorySpace
from anchoring.model import Anchor
from anchoring.store import AnchorChange, Commit, MemoryLog, WriteBatch

pytestmark = pytest.mark.anyio

MakeAnchor = Callable[..., Anchor]


@pytest.fixture
def shared() -> MemoryLog:
    return MemoryLog(retain=True)


@pytest.fixture
def a(shared: MemoryLog) -> MemorySpace:
    return MemorySpace(log=shared, origin="a")


@pytest.fixture
def b(shared: MemoryLog) -> MemorySpace:
    return MemorySpace(log=shared, origin="b")


async def test_a_commit_after_another_process_catches_up_first(
    a: MemorySpace, b: MemorySpace, make_anchor: MakeAnchor
) -> None:
    await a.create(make_anchor("cup-1"))
    # b has not seen a's commit: its append at the same sequence number loses the race,
    # it reads a's commit, and commits after it.
    await b.create(make_anchor("cup-2"))
    assert b.revision == 2
    assert sorted(x.symbol for x in b.index) == ["cup-1", "cup-2"]
    assert b.stats.retries == 1
    await a.catch_up()
    assert sorted(x.symbol for x in a.index) == ["cup-1", "cup-2"]


async def test_the_same_symbol_is_refused_after_catching_up(
    a: MemorySpace, b: MemorySpace, make_anchor: MakeAnchor
) -> None:
    await a.create(make_anchor("cup-1"))
    with pytest.raises(DuplicateSymbolError):
        await b.create(make_anchor("cup-1"))
    assert [s for s in await b.allocate_symbols("cup", 2)] == ["cup-2", "cup-3"]
    assert await a.allocate_symbol("cup") == "cup-4"  # the numbers are shared


async def test_a_stale_update_is_refused_not_written_over_the_newer_one(
    a: MemorySpace, b: MemorySpace, make_anchor: MakeAnchor
) -> None:
    cup = await a.create(make_anchor("cup-1"))
    await b.catch_up()
    seen_by_b = b.index.get("cup-1")
    assert seen_by_b is not None
    await a.update(cup.replace(color="blue"))
    with pytest.raises(ConflictError) as caught:
        await b.update(seen_by_b.replace(color="green"))
    assert caught.value.expected == 1
    assert b.index.get("cup-1").color == "blue"  # type: ignore[union-attr]
    assert b.stats.refused == 1


async def test_a_stale_update_with_a_rebase_is_reapplied_on_the_new_state(
    a: MemorySpace, b: MemorySpace, make_anchor: MakeAnchor
) -> None:
    cup = await a.create(make_anchor("cup-1", position=(0.0, 0.0, 0.8)))
    await b.catch_up()
    old = b.index.get("cup-1")
    assert old is not None
    await a.update(cup.replace(color="blue"))

    def move(anchor: Anchor) -> Anchor:
        return anchor.replace(position=(1.0, 0.0, 0.8))

    await b.apply(WriteBatch().update(move(old), rebase=move))
    final = b.index.get("cup-1")
    assert final is not None
    assert (final.color, final.position, final.rev) == ("blue", (1.0, 0.0, 0.8), 3)


async def test_an_update_of_an_anchor_merged_meanwhile_lands_on_the_keeper(
    make_anchor: MakeAnchor,
) -> None:
    space = MemorySpace()
    await space.create(make_anchor("cup-1", t=1.0))
    cup2 = await space.create(make_anchor("cup-2", t=2.0))
    mid_frame = cup2.replace(color="blue")  # computed before the merge
    await space.merge("cup-1", ["cup-2"])

    def recolour(anchor: Anchor) -> Anchor:
        return anchor.replace(color="blue")

    changes = await space.apply(WriteBatch().update(mid_frame, rebase=recolour))
    assert [c.symbol for c in changes] == ["cup-1"]
    keeper = space.index.get("cup-2")
    assert keeper is not None
    assert (keeper.symbol, keeper.color, keeper.merged) == ("cup-1", "blue", ("cup-2",))


async def test_hooks_fill_fields_before_the_only_write(make_anchor: MakeAnchor) -> None:
    space = MemorySpace()
    heard: list[AnchorChange] = []
    space.add_listener(heard.extend)

    def paths(anchors: list[Anchor]) -> list[Anchor]:
        return [x.replace(hypernyms=("cup.n.01", "container.n.01")) for x in anchors]

    space.add_hook(paths)
    await space.create(make_anchor("cup-1"))
    assert space.writes == 1
    assert [c.anchor.hypernyms for c in heard if c.anchor] == [("cup.n.01", "container.n.01")]


class DownLog(MemoryLog):
    async def append(self, commit: Commit) -> None:
        raise StoreUnavailableError("down")


async def test_listeners_hear_only_durable_commits(make_anchor: MakeAnchor) -> None:
    space = MemorySpace(log=DownLog())
    heard: list[AnchorChange] = []
    space.add_listener(heard.extend)
    with pytest.raises(StoreUnavailableError):
        await space.create(make_anchor("cup-1"))
    assert heard == []
    assert "cup-1" not in space.index
    assert space.revision == 0


async def test_a_partition_is_anchored_by_its_lease_holder_only(
    a: MemorySpace, b: MemorySpace, make_anchor: MakeAnchor
) -> None:
    lease = await a.take_lease("kitchen", ttl_s=60.0)
    assert (lease.holder, lease.epoch) == ("a", 1)
    with pytest.raises(PartitionLeaseError):
        await b.take_lease("kitchen", ttl_s=60.0)
    frame = WriteBatch(partition="kitchen", frame=10.0).create(make_anchor("cup-1"))
    with pytest.raises(PartitionLeaseError):
        await b.apply(frame)
    await a.apply(frame)
    again = WriteBatch(partition="kitchen", frame=10.0).create(make_anchor("cup-2"))
    with pytest.raises(DuplicateFrameError):  # a re-sent frame is not anchored twice
        await a.apply(again)
    assert a.holds("kitchen")
    assert not b.holds("kitchen")


async def test_an_expired_lease_is_taken_over_with_a_new_epoch(
    a: MemorySpace, b: MemorySpace, make_anchor: MakeAnchor
) -> None:
    await a.take_lease("kitchen", ttl_s=-1.0)  # expired at once: the holder died
    lease = await b.take_lease("kitchen", ttl_s=60.0)
    assert (lease.holder, lease.epoch) == ("b", 2)
    await a.catch_up()
    with pytest.raises(PartitionLeaseError):  # the old holder is fenced off
        await a.apply(WriteBatch(partition="kitchen", frame=1.0).create(make_anchor("cup-1")))


def _recolour(color: str) -> Callable[[Anchor], Anchor]:
    def apply(anchor: Anchor) -> Anchor:
        return anchor.replace(color=color)

    return apply


async def test_a_rebasable_update_of_an_anchor_deleted_meanwhile_is_dropped(
    make_anchor: MakeAnchor,
) -> None:
    space = MemorySpace()
    cup1 = await space.create(make_anchor("cup-1"))
    cup2 = await space.create(make_anchor("cup-2"))
    await space.delete("cup-2")  # between a frame's matching and its commit
    frame = WriteBatch()
    frame.update(cup1.replace(color="blue"), rebase=_recolour("blue"))
    frame.update(cup2.replace(color="blue"), rebase=_recolour("blue"))
    changes = await space.apply(frame)
    assert [c.symbol for c in changes] == ["cup-1"]
    assert space.stats.vanished == 1
    with pytest.raises(AnchorNotFoundError):  # without a rebase it is the caller's mistake
        await space.update(cup2.replace(color="green"))


async def test_two_updates_that_land_on_one_keeper_make_one_write(
    make_anchor: MakeAnchor,
) -> None:
    space = MemorySpace()
    keeper = await space.create(make_anchor("cup-1", position=(0.0, 0.0, 0.8)))
    other = await space.create(make_anchor("cup-2"))
    await space.merge("cup-1", ["cup-2"])

    def move(anchor: Anchor) -> Anchor:
        return anchor.replace(position=(1.0, 0.0, 0.8))

    frame = WriteBatch()
    frame.update(keeper.replace(color="blue"), rebase=_recolour("blue"))
    frame.update(move(other), rebase=move)
    changes = await space.apply(frame)
    assert [c.symbol for c in changes] == ["cup-1"]
    final = space.index.get("cup-1")
    assert final is not None
    assert (final.color, final.position, final.rev) == ("blue", (1.0, 0.0, 0.8), 3)

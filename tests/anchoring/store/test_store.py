"""AnchorStore against a real MongoDB wire-protocol server."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from anchoring.errors import (
    AnchorNotFoundError,
    DuplicateFrameError,
    DuplicateSymbolError,
    InvalidAnchorError,
)
from anchoring.model import Anchor, ChangeKind, Observation
from anchoring.store import AnchorChange, AnchorQuery, AnchorStore, StoreConfig, WriteBatch
from anchoring.store.mongo_log import HEADS, LOG

pytestmark = pytest.mark.anyio


async def test_create_reload_round_trip(
    store: AnchorStore, reopen: Callable[[], AnchorStore], make_anchor: Callable[..., Anchor]
) -> None:
    anchor = make_anchor(
        "mug-1", extra={"source": "test"}, hypernyms=("cup.n.01", "container.n.01")
    )
    await store.create(anchor)
    async with reopen() as again:
        loaded = again.index.get("mug-1")
    assert loaded is not None
    assert loaded.description == anchor.description
    assert loaded.position == anchor.position
    assert loaded.hypernyms == ("cup.n.01", "container.n.01")
    assert loaded.extra == {"source": "test"}
    assert loaded.created == pytest.approx(anchor.created, abs=1e-3)  # BSON dates keep ms
    assert loaded.color_histogram is not None
    assert anchor.color_histogram is not None
    np.testing.assert_array_equal(loaded.color_histogram, anchor.color_histogram)
    assert [o.position for o in loaded.history] == [o.position for o in anchor.history]


async def test_indexes_exist(store: AnchorStore) -> None:
    indexes = {i["name"]: i async for i in await store.db[LOG].list_indexes()}
    assert list(indexes["symbols"]["key"]) == ["symbols"]


async def test_symbols_are_unique_across_restarts(
    store: AnchorStore, reopen: Callable[[], AnchorStore], make_anchor: Callable[..., Anchor]
) -> None:
    first = await store.allocate_symbols("cup", 2)
    assert first == ["cup-1", "cup-2"]
    await store.create(make_anchor("cup-2"))
    await store.delete("cup-2")
    async with reopen() as again:
        # cup-2 was deleted: its number is never handed out again.
        assert await again.allocate_symbol("cup") == "cup-3"
        await again.create(make_anchor("cup-7"))
    async with reopen() as third:
        assert await third.allocate_symbol("Cup") == "cup-8"


async def test_duplicate_and_missing_symbols_are_refused(
    store: AnchorStore, make_anchor: Callable[..., Anchor]
) -> None:
    await store.create(make_anchor("mug-1"))
    with pytest.raises(DuplicateSymbolError):
        await store.create(make_anchor("mug-1"))
    with pytest.raises(AnchorNotFoundError):
        await store.update(make_anchor("mug-9"))
    with pytest.raises(AnchorNotFoundError):
        await store.delete("mug-9")
    with pytest.raises(InvalidAnchorError):
        await store.apply(WriteBatch().update(make_anchor("mug-1")).update(make_anchor("mug-1")))
    assert len(store.index) == 1


async def test_batch_larger_than_a_chunk_is_applied_in_order(
    store: AnchorStore, reopen: Callable[[], AnchorStore], make_anchor: Callable[..., Anchor]
) -> None:
    seen: list[AnchorChange] = []
    store.add_listener(seen.extend)
    batch = WriteBatch()
    for i in range(1, 101):  # 100 statements: more than three 32-statement chunks
        batch.create(make_anchor(f"apple-{i}", color="green" if i % 2 else "red"))
    changes = await store.apply(batch)
    assert [c.symbol for c in changes] == [f"apple-{i}" for i in range(1, 101)]
    assert seen == changes
    assert all(c.kind is ChangeKind.CREATED for c in changes)
    async with reopen() as again:
        assert again.index.count(AnchorQuery(category="apple", color="green")) == 50


async def test_history_is_bounded_and_ordered(
    mongo_uri: str, database_name: str, make_anchor: Callable[..., Anchor]
) -> None:
    async with AnchorStore(StoreConfig(mongo_uri, database=database_name, history_limit=5)) as st:
        anchor = await st.create(make_anchor("ball-1", t=100.0))
        for step in range(1, 12):
            anchor = anchor.observe(
                Observation(100.0 + step, (float(step), 0.0, 0.0)), history_limit=1000
            )
            anchor = await st.update(anchor)
        stored = st.index.get("ball-1")
        assert stored is not None
        assert [o.t for o in stored.history] == [107.0, 108.0, 109.0, 110.0, 111.0]
        assert stored.position == (11.0, 0.0, 0.0)
        assert stored.last_seen == 111.0
    async with AnchorStore(StoreConfig(mongo_uri, database=database_name, history_limit=5)) as st:
        reloaded = st.index.get("ball-1")
        assert reloaded is not None
        assert [o.position[0] for o in reloaded.history] == [7.0, 8.0, 9.0, 10.0, 11.0]


async def test_merge_keeps_old_ids(
    store: AnchorStore, reopen: Callable[[], AnchorStore], make_anchor: Callable[..., Anchor]
) -> None:
    await store.create(make_anchor("apple-1", t=10.0))
    await store.create(make_anchor("apple-2", t=20.0))
    await store.create(make_anchor("apple-3", t=30.0))
    merged = await store.merge("apple-1", ["apple-3"])
    merged = await store.merge("apple-2", ["apple-1"])
    assert merged.merged == ("apple-1", "apple-3")
    assert merged.last_seen == 30.0
    assert [o.t for o in merged.history] == [10.0, 20.0, 30.0]
    async with reopen() as again:
        for old in ("apple-1", "apple-2", "apple-3"):
            got = again.index.get(old)
            assert got is not None
            assert got.symbol == "apple-2"
        assert len(again.index) == 1
        assert (await again.fetch("apple-3")).symbol == "apple-2"


async def test_set_hypernyms_updates_every_anchor_of_a_synset(
    store: AnchorStore, reopen: Callable[[], AnchorStore], make_anchor: Callable[..., Anchor]
) -> None:
    for i in range(1, 4):
        await store.create(make_anchor(f"milk-{i}"))
    await store.create(make_anchor("mug-1"))
    path = ("entity.n.01", "food.n.01", "dairy_product.n.01", "milk.n.01")
    assert await store.set_hypernyms("milk.n.01", path) == 3
    assert await store.set_hypernyms("milk.n.01", path) == 0
    async with reopen() as again:
        assert sorted(again.index.symbols(AnchorQuery(hypernym="food.n.01"))) == [
            "milk-1",
            "milk-2",
            "milk-3",
        ]
    # The commits that wrote an anchor are found in MongoDB itself by its symbol (the
    # anchor inside is packed BSON: mongo_log module docs).
    assert await store.db[LOG].count_documents({"symbols": "milk-2"}) == 2


async def test_every_change_is_one_commit_and_compaction_keeps_the_state(
    mongo_uri: str, database_name: str, make_anchor: Callable[..., Anchor]
) -> None:
    config = StoreConfig(mongo_uri, database=database_name, compact_after=10**9)
    async with AnchorStore(config) as st:
        await st.create(make_anchor("cup-1", t=1.0))
        await st.create(make_anchor("cup-2", t=1.0))
        for step in range(2, 21):  # revisions 2-20 of cup-1: a keyframe at 16 (log_codec)
            await st.update(st.index.get("cup-1").replace(last_seen=float(step)))  # type: ignore[union-attr]
        await st.delete("cup-2")
        assert await st.db[LOG].count_documents({}) == 22
        assert st.revision == 22
        deleted = await st.compact(retention_s=0.0)
        # cup-1's create and its deltas before the keyframe (revisions 2-15), and cup-2's
        # create (its delete is kept); the keyframe and the deltas after it stay.
        assert deleted == 16
        assert await st.db[LOG].count_documents({}) == 6
    async with AnchorStore(config) as again:
        assert [a.symbol for a in again.index] == ["cup-1"]
        assert again.index.get("cup-1").last_seen == 20.0  # type: ignore[union-attr]
        assert again.index.get("cup-1").rev == 20  # type: ignore[union-attr]
        assert again.revision == 22
        assert await again.allocate_symbol("cup") == "cup-3"
        assert await again.compact(retention_s=0.0) == 0


async def test_compaction_runs_by_itself(
    mongo_uri: str, database_name: str, make_anchor: Callable[..., Anchor]
) -> None:
    config = StoreConfig(mongo_uri, database=database_name, compact_after=5, retention_s=0.0)
    async with AnchorStore(config) as st:
        anchor = await st.create(make_anchor("ball-1", t=0.0))
        for step in range(1, 20):
            anchor = await st.update(anchor.replace(last_seen=float(step)))
    # close() waited for the compaction that the keyframe at revision 16 started (it
    # superseded the 15 commits before it).
    async with AnchorStore(config) as again:
        remaining = await again.db[LOG].count_documents({"symbols": "ball-1"})
        assert remaining < 20
        assert again.index.get("ball-1").last_seen == 19.0  # type: ignore[union-attr]


async def test_import_many(store: AnchorStore, make_anchor: Callable[..., Anchor]) -> None:
    anchors = [make_anchor(f"pasta-{i}") for i in range(1, 1201)]
    progress: list[int] = []
    assert await store.import_anchors(anchors, batch_size=500, progress=progress.append) == 1200
    assert progress == [500, 500, 200]
    assert await store.allocate_symbol("pasta") == "pasta-1201"
    with pytest.raises(DuplicateSymbolError):
        await store.import_anchors([make_anchor("pasta-7")])


async def test_compaction_drops_the_heads_behind_the_newest(
    mongo_uri: str, database_name: str, make_anchor: Callable[..., Anchor]
) -> None:
    """Every process that wrote leaves a head; followers need only the newest."""
    for origin in ("p1", "p2", "p3"):  # three processes, one after the other
        config = StoreConfig(mongo_uri, database=database_name, compact_after=10**9, origin=origin)
        async with AnchorStore(config) as st:
            await st.create(make_anchor(f"cup-{origin[1]}"))
            cup = st.index.get("cup-1")
            assert cup is not None
            for step in range(16):  # to a keyframe, so that compaction has work
                cup = await st.update(cup.replace(last_seen=float(step + 2)))
            heads = await st.db[HEADS].count_documents({})
            if origin == "p3":
                assert heads == 3
                assert await st.compact(retention_s=0.0) > 0
                assert [h["_id"] for h in await st.db[HEADS].find({}).to_list(None)] == ["p3"]
                assert st.index.get("cup-1").last_seen == 17.0  # type: ignore[union-attr]


async def test_compaction_keeps_the_newest_lease_and_frame_of_a_partition(
    mongo_uri: str, database_name: str, make_anchor: Callable[..., Anchor]
) -> None:
    config = StoreConfig(mongo_uri, database=database_name, compact_after=10**9, origin="p1")
    async with AnchorStore(config) as st:
        for _ in range(5):  # renewals
            await st.take_lease("kitchen", ttl_s=60.0)
        cup = await st.create(make_anchor("cup-1"))
        for stamp, color in ((1.0, "blue"), (2.0, "green")):
            batch = WriteBatch(partition="kitchen", frame=stamp)
            cup = (await st.apply(batch.update(cup.replace(color=color))))[0].anchor  # type: ignore[assignment]
        # 4 superseded renewals; cup-1's create and the first frame's commit stay, as the
        # second frame's put is a delta on them (log_codec module docs).
        assert await st.compact(retention_s=0.0) == 4
    async with AnchorStore(config) as again:
        lease = again.lease("kitchen")
        assert lease is not None
        assert (lease.holder, lease.epoch) == ("p1", 1)
        assert again.last_frame("kitchen") == 2.0
        stale = WriteBatch(partition="kitchen", frame=2.0)
        with pytest.raises(DuplicateFrameError):  # a re-sent frame, even after a restart
            await again.apply(stale.update(again.index.get("cup-1").replace(color="red")))  # type: ignore[union-attr]

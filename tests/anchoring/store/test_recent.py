"""The followers' copy of a commit: puts that appended observations travel as deltas."""

from __future__ import annotations

from collections.abc import Callable

import bson
import pytest

from anchoring.errors import InvalidAnchorError
from anchoring.management import MemorySpace
from anchoring.model import Anchor, Observation
from anchoring.store import MemoryLog
from anchoring.store.codec import encode_anchor
from anchoring.store.mongo_log import decode_commit, decode_recent, encode_commit, encode_recent

pytestmark = pytest.mark.anyio


async def test_a_delta_rebuilds_the_writers_state_on_the_followers(
    make_anchor: Callable[..., Anchor],
) -> None:
    log = MemoryLog(retain=True)
    writer = MemorySpace(history_limit=3, log=log, origin="w")
    follower = MemorySpace(history_limit=3, log=log, origin="f")
    ball = await writer.create(make_anchor("ball-1", t=0.0))
    await follower.catch_up()
    for step in range(1, 5):
        seen = ball.observe(Observation(float(step), (float(step), 0.0, 0.0)), history_limit=3)
        ball = await writer.update(seen)
        (commit,) = [c for c in log.commits() if c.seq == writer.revision]
        log_doc = encode_commit(commit, "cid")
        recent = bson.decode(bson.encode(encode_recent(commit, log_doc)))
        full = bson.decode(bson.encode(log_doc))
        (op,) = recent["ops"]
        assert "h" not in op  # only the new observation travels
        assert len(bson.decode(op["tail"])["h"]) == 1
        assert len(bson.encode(recent)) < len(bson.encode(full))
        rebuilt = decode_recent(recent, follower.index.get, follower.history_limit)
        assert rebuilt is not None
        assert follower.receive(rebuilt)
        mirrored = follower.index.get("ball-1")
        assert mirrored is not None
        assert mirrored.history == ball.history == decode_commit(full).ops[0].anchor.history  # type: ignore[union-attr]
        assert mirrored.rev == ball.rev


async def test_a_delta_that_does_not_fit_the_followers_state_is_refused(
    make_anchor: Callable[..., Anchor],
) -> None:
    log = MemoryLog(retain=True)
    writer = MemorySpace(log=log, origin="w")
    ball = await writer.create(make_anchor("ball-1", t=0.0))
    ball = await writer.update(ball.observe(Observation(1.0, (1.0, 0.0, 0.0)), history_limit=64))
    await writer.update(ball.observe(Observation(2.0, (2.0, 0.0, 0.0)), history_limit=64))
    behind = MemorySpace(log=MemoryLog(), origin="f")  # has seen only the create
    behind.load([log.commits()[0].ops[0].anchor])  # type: ignore[list-item]
    last_commit = log.commits()[-1]
    last = encode_recent(last_commit, encode_commit(last_commit, "cid"))
    assert decode_recent(last, behind.index.get, 64) is None  # read the log instead


async def test_a_merged_history_travels_whole(make_anchor: Callable[..., Anchor]) -> None:
    log = MemoryLog(retain=True)
    space = MemorySpace(log=log)
    await space.create(make_anchor("cup-1", t=1.0))
    await space.create(make_anchor("cup-2", t=0.5))  # its observation goes first
    await space.merge("cup-1", ["cup-2"])
    merge = log.commits()[-1]
    doc = encode_recent(merge, encode_commit(merge, "cid"))
    keeper = doc["ops"][0]
    assert "tail" not in keeper
    assert len(bson.decode(keeper["h"])["h"]) == 2


async def test_the_log_holds_each_anchor_as_one_opaque_bson_value(
    make_anchor: Callable[..., Anchor],
) -> None:
    """FerretDB converts every element of a document it reads or writes: an anchor with a
    64-entry history is ~1,000 elements as sub-documents, two as packed BSON."""
    log = MemoryLog(retain=True)
    space = MemorySpace(log=log)
    cup = await space.create(make_anchor("cup-1", t=1.0))
    for step in range(2, 10):
        cup = await space.update(
            cup.observe(Observation(float(step), (0.1 * step, 0.0, 0.0)), history_limit=64)
        )
    commit = log.commits()[-1]
    doc = bson.decode(bson.encode(encode_commit(commit, "cid")))
    (op,) = doc["ops"]
    assert set(op) == {"s", "k", "rev", "a", "h"}
    assert isinstance(op["a"], bytes)
    assert isinstance(op["h"], bytes)
    decoded = decode_commit(doc).ops[0].anchor
    assert decoded is not None
    assert decoded.history == cup.history
    assert decoded.rev == cup.rev


def test_a_commit_written_before_the_log_was_packed_still_reads(
    make_anchor: Callable[..., Anchor],
) -> None:
    cup = make_anchor("cup-1", t=1.0)
    legacy = {
        "_id": "000000000001",
        "seq": 1,
        "t": 1.0,
        "ops": [
            {"s": "cup-1", "k": "create", "rev": 1, "doc": encode_anchor(cup, rev=1, updated=1.0)}
        ],
    }
    (op,) = decode_commit(legacy).ops
    assert op.anchor is not None
    assert op.anchor.history == cup.history


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"a": "not binary"}, "an anchor is not binary"),
        ({"a": b"\x05\x00\x00\x00"}, "not a BSON document"),
    ],
)
def test_a_packed_entry_that_cannot_be_read_is_named(
    entry: dict[str, object], message: str
) -> None:
    doc = {
        "_id": "000000000001",
        "seq": 1,
        "t": 1.0,
        "ops": [{"s": "cup-1", "k": "put", "rev": 2, **entry}],
    }
    with pytest.raises(InvalidAnchorError, match=message):
        decode_commit(doc)

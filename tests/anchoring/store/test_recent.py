"""The followers' copy of a commit: puts that appended observations travel as deltas."""

from __future__ import annotations

from collections.abc import Callable

import bson
import pytest

from anchoring.management import MemorySpace
from anchoring.model import Anchor, Observation
from anchoring.store import MemoryLog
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
        assert recent["ops"][0]["doc"]["history"] == []  # only the new observation travels
        assert len(recent["ops"][0]["tail"]) == 1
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
    assert len(keeper["doc"]["history"]) == 2

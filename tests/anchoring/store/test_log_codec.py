"""The commit documents of the log: packed anchors, history deltas, keyframes."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import bson
import pytest

from anchoring.errors import InvalidAnchorError
from anchoring.management import MemorySpace
from anchoring.model import Anchor, Observation
from anchoring.store import MemoryLog
from anchoring.store.codec import encode_anchor
from anchoring.store.log import KEYFRAME_EVERY, Commit
from anchoring.store.log_codec import CommitDecoder, encode_commit

pytestmark = pytest.mark.anyio


def _wire(commit: Commit) -> dict[str, Any]:
    """The commit's document as a reader gets it back from the database."""
    return dict(bson.decode(bson.encode(encode_commit(commit, "cid"))))


async def _observed(space: MemorySpace, anchor: Anchor, steps: range) -> Anchor:
    for step in steps:
        seen = Observation(float(step), (0.1 * step, 0.0, 0.0))
        anchor = await space.update(anchor.observe(seen, history_limit=space.history_limit))
    return anchor


async def test_a_delta_rebuilds_the_writers_state_on_a_reader(
    make_anchor: Callable[..., Anchor],
) -> None:
    log = MemoryLog(retain=True)
    writer = MemorySpace(history_limit=3, log=log, origin="w")
    reader = MemorySpace(history_limit=3, log=MemoryLog(), origin="r")
    decoder = CommitDecoder(reader.index.get, reader.history_limit)
    ball = await writer.create(make_anchor("ball-1", t=0.0))
    reader.load([ball])
    for step in range(1, 5):
        ball = await _observed(writer, ball, range(step, step + 1))
        doc = _wire(log.commits()[-1])
        (entry,) = doc["ops"]
        assert "h" not in entry  # only the new observation travels
        assert len(bson.decode(entry["tail"])["h"]) == 1
        commit = decoder.decode(doc)
        reader.revision = commit.seq - 1
        assert reader.receive(commit)
        mirrored = reader.index.get("ball-1")
        assert mirrored is not None
        assert mirrored.history == ball.history
        assert mirrored.rev == ball.rev


async def test_every_keyframe_revision_carries_the_whole_history(
    make_anchor: Callable[..., Anchor],
) -> None:
    log = MemoryLog(retain=True)
    space = MemorySpace(log=log)
    cup = await space.create(make_anchor("cup-1", t=0.0))
    await _observed(space, cup, range(1, 2 * KEYFRAME_EVERY + 1))
    whole = {
        entry["rev"] for commit in log.commits() for entry in _wire(commit)["ops"] if "h" in entry
    }
    assert whole == {1, KEYFRAME_EVERY, 2 * KEYFRAME_EVERY}  # the create and the keyframes


async def test_a_delta_that_does_not_fit_waits_for_the_next_keyframe(
    make_anchor: Callable[..., Anchor],
) -> None:
    log = MemoryLog(retain=True)
    space = MemorySpace(log=log)
    cup = await space.create(make_anchor("cup-1", t=0.0))
    cup = await _observed(space, cup, range(1, KEYFRAME_EVERY + 1))  # revisions 2-17
    docs = [_wire(c) for c in log.commits()[3:]]  # as if compaction took the create
    commits = CommitDecoder(lambda _: None, space.history_limit).decode_run(docs)
    revs = [op.rev for c in commits for op in c.ops]
    assert revs == [KEYFRAME_EVERY, KEYFRAME_EVERY + 1]  # skipped until the keyframe
    rebuilt = commits[-1].ops[0].anchor
    assert rebuilt is not None
    assert rebuilt.history == cup.history
    assert rebuilt.rev == cup.rev


async def test_a_merged_history_travels_whole(make_anchor: Callable[..., Anchor]) -> None:
    log = MemoryLog(retain=True)
    space = MemorySpace(log=log)
    await space.create(make_anchor("cup-1", t=1.0))
    await space.create(make_anchor("cup-2", t=0.5))  # its observation goes first
    await space.merge("cup-1", ["cup-2"])
    keeper = _wire(log.commits()[-1])["ops"][0]
    assert "tail" not in keeper
    assert len(bson.decode(keeper["h"])["h"]) == 2


async def test_the_log_holds_each_anchor_as_opaque_bson(
    make_anchor: Callable[..., Anchor],
) -> None:
    """FerretDB converts every element of a document it reads or writes: an anchor with a
    64-entry history is ~1,000 elements as sub-documents, two as packed BSON."""
    log = MemoryLog(retain=True)
    space = MemorySpace(log=log)
    cup = await space.create(make_anchor("cup-1", t=1.0))
    (entry,) = _wire(log.commits()[-1])["ops"]
    assert set(entry) == {"s", "k", "rev", "a", "h"}
    assert isinstance(entry["a"], bytes)
    assert isinstance(entry["h"], bytes)
    (op,) = CommitDecoder(lambda _: None, 64).decode(_wire(log.commits()[-1])).ops
    assert op.anchor is not None
    assert op.anchor.history == cup.history
    assert op.anchor.rev == cup.rev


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
    (op,) = CommitDecoder(lambda _: None, 64).decode(legacy).ops
    assert op.anchor is not None
    assert op.anchor.history == cup.history


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"a": "not binary"}, "an anchor is not binary"),
        ({"a": b"\x05\x00\x00\x00", "h": b""}, "not a BSON document"),
        ({"k": "teleport"}, "invalid commit"),
        ({"a": bson.encode({"_id": "cup-1"})}, "invalid anchor document"),
    ],
)
def test_a_damaged_entry_is_named(entry: dict[str, object], message: str) -> None:
    doc = {
        "_id": "000000000001",
        "seq": 1,
        "t": 1.0,
        "ops": [{"s": "cup-1", "k": "put", "rev": 2, **entry}],
    }
    decoder = CommitDecoder(lambda _: None, 64)
    with pytest.raises(InvalidAnchorError, match=message):
        decoder.decode(doc)
    assert decoder.decode_run([doc]) == []  # a run skips it, with a warning

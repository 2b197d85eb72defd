"""A perception partition survives the death of the process that anchors it.

Process A anchors the frames of partition ``kitchen`` under its lease and is killed
mid-stream (SIGKILL: no clean-up). The stream goes to process B and, as a client that lost
its connection does, re-sends the frames it has no confirmation for. B waits out A's lease,
takes the partition over with a new epoch, refuses the re-sent frames A had anchored, and
anchors the rest: in the log every frame is anchored exactly once.
"""

from __future__ import annotations

import pytest

from anchoring.store import AnchorStore, StoreConfig
from tests.anchoring.store.child import Child

pytestmark = pytest.mark.anyio

TTL = 1.0
FRAMES = [1_700_000_000.0 + 0.1 * i for i in range(40)]


async def start(uri: str, database: str, name: str) -> Child:
    child = await Child.start(
        "tests.anchoring.store.stream_worker", uri, database, name, "kitchen", str(TTL)
    )
    assert (await child.read()) == {"ready": name}
    return child


async def test_a_killed_holder_is_taken_over_without_double_or_lost_frames(
    mongo_uri: str, database_name: str
) -> None:
    a = await start(mongo_uri, database_name, "a")
    b = await start(mongo_uri, database_name, "b")
    try:
        confirmed = [await a.ask(repr(stamp)) for stamp in FRAMES[:25]]
        assert all("anchored" in c for c in confirmed)
        # The last frames were sent but their confirmations never arrived: A dies.
        assert a.process.stdin is not None
        for stamp in FRAMES[25:28]:
            a.process.stdin.write(f"{stamp!r}\n".encode())
        a.process.kill()
        await a.process.wait()
        # The client re-sends everything after the last confirmed frame to B.
        replies = [await b.ask(repr(stamp)) for stamp in FRAMES[25:]]
    finally:
        for child in (a, b):
            await child.end()
    anchored_by_b = [r["anchored"] for r in replies if "anchored" in r]
    duplicates = [r["duplicate"] for r in replies if "duplicate" in r]
    assert sorted(anchored_by_b + duplicates) == FRAMES[25:]

    async with AnchorStore(StoreConfig(mongo_uri, database=database_name)) as store:
        commits = await store.log.read_all()  # type: ignore[attr-defined]
        lease = store.lease("kitchen")
    frames = [c.frame for c in commits if c.frame is not None]
    assert sorted(frames) == FRAMES  # every frame anchored, none twice
    assert len(frames) == len(set(frames))
    assert lease is not None
    assert (lease.holder, lease.epoch) == ("b", 2)
    holders = {c.frame: c.origin for c in commits if c.frame is not None}
    assert all(holders[s] == "a" for s in FRAMES[:25])

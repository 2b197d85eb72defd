"""Several server processes on one database: real processes, one real FerretDB.

Three worker processes (``tests/anchoring/store/worker.py``) write the same anchors at once
— acquisitions of one class, read-modify-write increments of one counter, merges of the
same balls, deletes — then each dumps its working set once its follower has caught up.
"""

from __future__ import annotations

from collections.abc import Callable

import pytest

from anchoring.model import Anchor
from anchoring.store import AnchorStore, StoreConfig
from tests.anchoring.store.child import Child
from tests.anchoring.store.worker import dump

pytestmark = pytest.mark.anyio

WORKERS = 3
ROUNDS = 20


async def start(uri: str, database: str, name: str) -> Child:
    return await Child.start("tests.anchoring.store.worker", uri, database, name, str(ROUNDS))


async def test_three_processes_converge_without_losing_an_update(
    mongo_uri: str, database_name: str, make_anchor: Callable[..., Anchor]
) -> None:
    async with AnchorStore(StoreConfig(mongo_uri, database=database_name)) as seed:
        await seed.create(make_anchor("counter-1"))
        for i in range(1, 7):
            await seed.create(make_anchor(f"ball-{i}", t=float(i)))
    workers = [await start(mongo_uri, database_name, f"w{k}") for k in range(WORKERS)]
    try:
        for w in workers:
            assert (await w.read())["ready"] >= 7
        for w in workers:  # all at once
            w.send("go")
        done = [await w.read() for w in workers]
        head = max(d["done"] for d in done)
        for w in workers:
            w.send(f"dump {head}")
        dumps = [(await w.read())["dump"] for w in workers]
    finally:
        for w in workers:
            await w.end()

    # Every process converged to the same anchor space, which is also what a restart loads.
    async with AnchorStore(StoreConfig(mongo_uri, database=database_name)) as fresh:
        assert fresh.revision == head
        reloaded = dump(fresh)
    for d in dumps:
        assert d == reloaded
    anchors = reloaded["anchors"]

    # Symbols are unique across processes, and a delete in one process is seen by all.
    created = [s for d in done for s in d["created"]]
    assert len(created) == len(set(created)) == WORKERS * ROUNDS
    deleted = {d["deleted"] for d in done}
    assert set(created) - deleted == {s for s in anchors if s.startswith("cup-")}

    # No increment is lost: each was a read-modify-write that retried on conflicts.
    assert anchors["counter-1"]["extra"] == {"count": WORKERS * ROUNDS}
    assert anchors["counter-1"]["rev"] == 1 + WORKERS * ROUNDS

    # Merges raced on the same balls: each ball was merged exactly once, into ball-1.
    assert anchors["ball-1"]["merged"] == [f"ball-{i}" for i in range(2, 7)]
    assert not any(s.startswith("ball-") and s != "ball-1" for s in anchors)
    assert sum(d["merges"]["merged"] for d in done) == 5
    # The workers really did interleave (each saw commits of the others).
    assert sum(d["stats"]["followed"] > 0 for d in done) >= WORKERS - 1, done

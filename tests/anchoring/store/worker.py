"""A server process's share of the anchor space, for the multi-process tests.

``python -m tests.anchoring.store.worker URI DATABASE NAME ROUNDS`` opens an
:class:`AnchorStore` on the shared database and, talking JSON lines on stdin/stdout:

1. prints ``{"ready": revision}`` once open, and waits for ``go``;
2. runs its workload, all of it against anchors the other workers write too: it acquires
   cups (symbols from the shared allocation), increments the shared ``counter-1`` by
   read-modify-write (retrying on conflicts), merges the shared balls into ``ball-1``, and
   deletes one of its own cups; prints ``{"done": revision, "created": [...], ...}``;
3. on ``dump HEAD`` waits — without reading the log itself — until its follower has applied
   every commit up to HEAD, then prints ``{"dump": {...}}``, the whole working set.
"""

from __future__ import annotations

import asyncio
import json
import sys
import time
from typing import Any

from anchoring.errors import AnchorNotFoundError, ConflictError, InvalidAnchorError
from anchoring.store import AnchorStore, StoreConfig
from tests.anchoring.store.conftest import make_anchor_factory


def dump(store: AnchorStore) -> dict[str, Any]:
    """The working set as plain data (what the processes must agree on)."""
    out = {}
    for anchor in store.index:
        out[anchor.symbol] = {
            "rev": anchor.rev,
            "category": anchor.category,
            "color": anchor.color,
            "position": list(anchor.position),
            "merged": sorted(anchor.merged),
            "extra": dict(anchor.extra),
            "history": len(anchor.history),
        }
    return {"anchors": out, "revision": store.revision}


async def increment(store: AnchorStore, symbol: str) -> int:
    """Add one to the anchor's ``extra.count`` by read-modify-write; return the retries."""
    retries = 0
    while True:
        current = store.index.get(symbol)
        assert current is not None
        count = int(current.extra.get("count", 0))
        try:
            await store.update(current.replace(extra={"count": count + 1}))
            return retries
        except ConflictError:
            retries += 1
            await store.catch_up()


async def workload(store: AnchorStore, name: str, rounds: int) -> dict[str, Any]:
    make = make_anchor_factory()
    created: list[str] = []
    retries = 0
    merges: dict[str, int] = {"merged": 0, "already": 0}
    for step in range(rounds):
        (symbol,) = await store.allocate_symbols("cup", 1)
        await store.create(make(symbol, color="blue", position=(float(step), 0.0, 0.8)))
        created.append(symbol)
        retries += await increment(store, "counter-1")
        ball = f"ball-{2 + step % 5}"
        try:
            await store.merge("ball-1", [ball])
            merges["merged"] += 1
        except (AnchorNotFoundError, InvalidAnchorError):
            merges["already"] += 1  # another process merged it first
    deleted = await store.delete(created[0])
    return {
        "done": store.revision,
        "created": created,
        "deleted": deleted.symbol,
        "retries": retries,
        "merges": merges,
        "stats": {"commits": store.stats.commits, "followed": store.stats.followed},
    }


async def main(uri: str, database: str, name: str, rounds: int) -> None:
    loop = asyncio.get_running_loop()
    reader = asyncio.StreamReader()
    await loop.connect_read_pipe(lambda: asyncio.StreamReaderProtocol(reader), sys.stdin)

    def say(message: dict[str, Any]) -> None:
        print(json.dumps(message), flush=True)

    config = StoreConfig(uri, database=database, origin=name, follow_poll_s=0.01)
    async with AnchorStore(config) as store:
        applied = asyncio.Event()
        store.add_listener(lambda changes: applied.set())
        say({"ready": store.revision})
        assert (await reader.readline()).strip() == b"go"
        say(await workload(store, name, rounds))
        command = (await reader.readline()).decode().split()
        assert command[0] == "dump"
        head = int(command[1])
        started = time.monotonic()
        while store.revision < head:
            applied.clear()
            await asyncio.wait_for(applied.wait(), timeout=30.0)
        say({"dump": dump(store), "waited_s": time.monotonic() - started})


if __name__ == "__main__":
    asyncio.run(main(sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])))

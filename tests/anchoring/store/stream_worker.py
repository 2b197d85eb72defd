"""A perception process for the partition take-over test.

``python -m tests.anchoring.store.stream_worker URI DATABASE NAME PARTITION TTL`` anchors the
frames whose stamps it reads on stdin (one number a line) as frames of PARTITION, taking and
renewing the partition's lease as the server's perception service does, and prints
``{"anchored": stamp}``, ``{"duplicate": stamp}`` or ``{"held": stamp}`` for each.
"""

from __future__ import annotations

import asyncio
import json
import sys
import time

from anchoring.errors import DuplicateFrameError, PartitionLeaseError
from anchoring.management import AnchorManager
from anchoring.store import AnchorStore, StoreConfig
from tests.anchoring.management.conftest import make_percept


async def main(uri: str, database: str, name: str, partition: str, ttl: float) -> None:
    loop = asyncio.get_running_loop()
    reader = asyncio.StreamReader()
    await loop.connect_read_pipe(lambda: asyncio.StreamReaderProtocol(reader), sys.stdin)
    config = StoreConfig(uri, database=database, origin=name, follow_poll_s=0.01)
    async with AnchorStore(config) as store:
        manager = AnchorManager(store)
        print(json.dumps({"ready": name}), flush=True)
        while line := (await reader.readline()).strip():
            stamp = float(line)
            percepts = [
                make_percept("coffee_mug", (0.0, 0.0, 0.8)),
                make_percept("apple", (0.5, 0.0, 0.8)),
            ]
            while True:
                try:
                    if not store.holds(partition, time.time() + ttl / 3):
                        await store.take_lease(partition, ttl)
                    await manager.process(percepts, stamp, partition=partition)
                    print(json.dumps({"anchored": stamp}), flush=True)
                except DuplicateFrameError:
                    print(json.dumps({"duplicate": stamp}), flush=True)
                except PartitionLeaseError:
                    # The lease of a holder that died runs out by itself.
                    lease = store.lease(partition)
                    await asyncio.sleep(max(lease.expires - time.time(), 0.01) if lease else 0.01)
                    await store.catch_up()
                    continue
                break


if __name__ == "__main__":
    args = sys.argv[1:]
    asyncio.run(main(args[0], args[1], args[2], args[3], float(args[4])))

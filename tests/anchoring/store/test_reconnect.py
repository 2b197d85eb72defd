"""The store survives a database crash: it reconnects and loses no acknowledged write.

Each test runs its own FerretDB so that killing it disturbs nobody else.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from pathlib import Path

import pytest

from anchoring.errors import StoreUnavailableError
from anchoring.model import Anchor
from anchoring.store import AnchorStore, StoreConfig
from anchoring.store.embedded import EmbeddedFerretDB, free_port

pytestmark = pytest.mark.anyio


def config(db: EmbeddedFerretDB, deadline: float) -> StoreConfig:
    return StoreConfig(db.uri, database="crash", timeout_s=1.0, write_deadline_s=deadline)


async def test_acknowledged_writes_survive_a_kill(
    ferretdb: EmbeddedFerretDB, make_anchor: Callable[..., Anchor]
) -> None:
    acknowledged: list[str] = []
    async with AnchorStore(config(ferretdb, deadline=2.0)) as store:
        for i in range(1, 21):
            await store.create(make_anchor(f"cup-{i}"))
            acknowledged.append(f"cup-{i}")
        ferretdb.kill()
        with pytest.raises(StoreUnavailableError):
            await store.create(make_anchor("cup-21"))
        # The refused write left the working set untouched.
        assert "cup-21" not in store.index
        ferretdb.start()
        # Same client, no reopen: the driver reconnects by itself.
        await store.create(make_anchor("cup-22"))
        acknowledged.append("cup-22")
    async with AnchorStore(config(ferretdb, deadline=2.0)) as again:
        assert sorted(a.symbol for a in again.index) == sorted(acknowledged)


async def test_a_write_waits_out_a_short_outage(
    ferretdb: EmbeddedFerretDB, make_anchor: Callable[..., Anchor]
) -> None:
    async with AnchorStore(config(ferretdb, deadline=30.0)) as store:
        plate = await store.create(make_anchor("plate-1"))
        ferretdb.kill()
        pending = asyncio.create_task(store.update(plate.replace(color="blue")))
        # The write is retrying against the dead server; bring the server back.
        await asyncio.to_thread(ferretdb.start)
        await pending
        assert store.index.get("plate-1").color == "blue"  # type: ignore[union-attr]
    async with AnchorStore(config(ferretdb, deadline=2.0)) as again:
        assert again.index.get("plate-1").color == "blue"  # type: ignore[union-attr]


async def test_open_fails_clearly_without_a_database(tmp_path: Path) -> None:
    port = free_port()
    store = AnchorStore(StoreConfig(f"mongodb://127.0.0.1:{port}/", timeout_s=0.5))
    with pytest.raises(StoreUnavailableError, match="unreachable"):
        await store.open()
    await store.close()

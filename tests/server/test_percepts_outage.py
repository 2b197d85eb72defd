"""Percept frames published while the database is down are held and anchored afterwards.

:class:`~server.services.perception.PerceptionService` on a store whose FerretDB (its own,
so that killing it disturbs nobody) is killed for longer than the store's timeout: the
frame being anchored fails with ``StoreUnavailableError`` and is kept at the head of the
queue, later frames queue behind it, and all of them are anchored, in order, once the
database is back. Nothing is lost, nothing is anchored twice.
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Iterator

import pytest

from anchoring.perception.messages import encode_message
from anchoring.store import AnchorStore, StoreConfig
from anchoring.store.embedded import EmbeddedFerretDB
from server.services.perception import PerceptionService
from tests.anchoring.management.conftest import make_percept

pytestmark = pytest.mark.anyio
T0 = 1_700_000_000.0
MUG, BOWL = make_percept(), make_percept("bowl", (0.5, 0.0, 0.8), color="blue")


class Logged(logging.Handler):
    """Sets ``event`` when the service logs a record containing ``text``."""

    def __init__(self, text: str) -> None:
        super().__init__()
        self.text = text
        self.event = asyncio.Event()

    def emit(self, record: logging.LogRecord) -> None:
        if self.text in record.getMessage():
            self.event.set()


@pytest.fixture
def holding() -> Iterator[Logged]:
    handler = Logged("holding percept frames")
    logger = logging.getLogger("server.services.perception")
    logger.addHandler(handler)
    yield handler
    logger.removeHandler(handler)


async def test_frames_wait_for_the_database_and_are_anchored_in_order(
    ferretdb: EmbeddedFerretDB, holding: Logged
) -> None:
    config = StoreConfig(ferretdb.uri, database="outage", timeout_s=0.5, write_deadline_s=0.5)
    async with AnchorStore(config) as store:
        service = PerceptionService(store, max_queue=64)
        try:
            service.on_message(encode_message([MUG], stamp=T0, frame_id="map"))
            await service.drain()
            ferretdb.kill()
            for k in range(1, 11):
                service.on_message(encode_message([MUG, BOWL], stamp=T0 + k, frame_id="map"))
            async with asyncio.timeout(60):  # a frame was refused and is held
                await holding.event.wait()
            assert service.stats.frames == 1
            await asyncio.to_thread(ferretdb.start)
            await service.drain()
        finally:
            await service.close()
        s = service.stats
        assert (s.frames, s.failed, s.dropped, service.queued) == (11, 0, 0, 0)
        assert [report.t for _, report in service.frames] == [T0 + k for k in range(11)]
    async with AnchorStore(config) as again:  # and it is all in the database
        assert sorted(a.symbol for a in again.index) == ["bowl-1", "coffee_mug-1"]
        assert again.index.get("bowl-1").last_seen == T0 + 10  # type: ignore[union-attr]

"""Percepts in: the ``/anchoring/percepts`` topic anchored frame by frame (issue 6, item 6).

A perception node publishes ``anchoring_msgs/PerceptArray`` messages (codec:
:mod:`anchoring.perception.messages`) on :data:`~anchoring.perception.messages.TOPIC`; every
message is one frame: :class:`PerceptionService` decodes it and hands it to the
:class:`~anchoring.management.AnchorManager`, which re-acquires, acquires and tracks anchors
and writes the frame to the store in one batch. The store's change feed then carries the
results to ``/anchoring/anchors`` subscribers, ``/anchoring/find`` and REST.

Messages are queued (at most ``max_queue`` frames; the oldest is dropped when full) and
processed one at a time, in arrival order, by one task, so a slow database never blocks
the WebSocket. While the database is unreachable the frame at the head waits (retried with
back-off) and later frames queue behind it: they are anchored, in order, once it is back.
An invalid message is logged and counted, and ``/anchoring/perception/status`` reports it
(a publish has no reply channel in rosbridge v2).

Wiring: ``perception_plugin`` is a server plugin (``Plugin = Callable[[Runtime], Any]``);
it listens on the topic with :meth:`Hub.add_topic_listener`. A message that does not decode
is rejected at once: the publisher gets an error ``status`` naming the field.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
from collections import deque
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any, Final

from prometheus_client.core import GaugeMetricFamily, Metric
from prometheus_client.registry import Collector

from anchoring.errors import (
    AnchoringError,
    DuplicateFrameError,
    InvalidAnchorError,
    PartitionLeaseError,
    StoreUnavailableError,
)
from anchoring.management import AnchorManager, FrameReport, ManagerConfig, Tracker
from anchoring.matching.model import MatchModel
from anchoring.perception.messages import MESSAGE_TYPE, TOPIC, PerceptMessage, decode_message
from anchoring.store import AnchorStore
from server.args import check_keys, opt_float, opt_int, opt_str
from server.metrics import counters
from server.rosbridge.hub import Hub
from server.runtime import Runtime

log = logging.getLogger(__name__)

STATUS_SERVICE: Final = "/anchoring/perception/status"
STATUS_TYPE: Final = "anchoring_msgs/PerceptionStatus"
FRAMES_SERVICE: Final = "/anchoring/perception/frames"
FRAMES_TYPE: Final = "anchoring_msgs/PerceptionFrames"
FRAMES_KEPT: Final = 1024  # anchored frames whose outcomes /anchoring/perception/frames serves
MessageCallback = Callable[[Mapping[str, Any]], None]
# waits for a database that went away: doubling from _RETRY_S up to _RETRY_MAX_S
_RETRY_S: Final = 0.1
_RETRY_MAX_S: Final = 2.0


@dataclass(slots=True)
class PerceptionStats:
    frames: int = 0
    percepts: int = 0
    acquired: int = 0
    reacquired: int = 0
    invalid: int = 0
    failed: int = 0
    dropped: int = 0
    duplicates: int = 0  # frames of a partition no newer than one anchored already
    held: int = 0  # times a frame waited for another process's partition lease to end
    waited: int = 0  # times a frame waited for the database to come back
    match_ms_total: float = 0.0
    write_ms_total: float = 0.0
    last_error: str = ""
    last_frame_stamp: float = 0.0


class PerceptionService:
    """Anchors percept messages in arrival order (see the module docs).

    Args:
        store: the anchor store.
        model: the match model (default: the shipped one).
        tracker: estimates unperceived anchors (issue 7), or ``None``.
        config: anchor-management settings.
        max_queue: frames waiting at most; the oldest is dropped beyond.

    Raises:
        MatchModelError: no model was given and the shipped one cannot be loaded.
    """

    def __init__(
        self,
        store: AnchorStore,
        *,
        model: MatchModel | None = None,
        tracker: Tracker | None = None,
        config: ManagerConfig | None = None,
        max_queue: int = 64,
        lease_ttl_s: float = 5.0,
    ) -> None:
        self.store = store
        self.lease_ttl_s = lease_ttl_s
        self.manager = AnchorManager(store, model, config=config, tracker=tracker)
        self.stats = PerceptionStats()
        self._queue: deque[PerceptMessage] = deque()
        self._max_queue = max_queue
        self._wake = asyncio.Event()
        self._idle = asyncio.Event()
        self._idle.set()
        self._task: asyncio.Task[None] | None = None
        # What became of each percept of the recent frames, for clients that score or
        # debug a stream (a publish has no reply in rosbridge v2).
        self.frames: deque[tuple[str, FrameReport]] = deque(maxlen=FRAMES_KEPT)

    # -- the topic callback ------------------------------------------------------------------

    def on_message(self, msg: Mapping[str, Any]) -> None:
        """Validate and queue one ``/anchoring/percepts`` message (called by the hub).

        Raises:
            InvalidAnchorError: the message does not decode (the hub rejects it and tells
                the publisher).
        """
        try:
            message = decode_message(msg)
        except InvalidAnchorError as exc:
            self.stats.invalid += 1
            self.stats.last_error = str(exc)
            raise
        if len(self._queue) >= self._max_queue:
            self._queue.popleft()
            self.stats.dropped += 1
            log.warning("percept queue full: dropped the oldest frame")
        self._queue.append(message)
        self._idle.clear()
        self._wake.set()
        if self._task is None or self._task.done():
            self._task = asyncio.get_running_loop().create_task(self._run(), name="percepts")

    async def handle(self, msg: Mapping[str, Any]) -> FrameReport:
        """Decode and anchor one message now.

        Raises:
            InvalidAnchorError: the message is invalid (nothing was anchored).
            StoreUnavailableError: the anchor store cannot be written.
        """
        return await self.anchor(decode_message(msg))

    async def anchor(self, message: PerceptMessage) -> FrameReport:
        """Anchor one decoded frame now.

        Raises:
            StoreUnavailableError: the anchor store cannot be written.
        """
        t = message.stamp if message.stamp > 0 else time.time()
        if message.partition:
            await self._hold_lease(message.partition)
        report = await self.manager.process(message.percepts, t, partition=message.partition)
        s = self.stats
        s.frames += 1
        s.percepts += len(message.percepts)
        s.acquired += len(report.acquired)
        s.reacquired += len(report.reacquired)
        s.match_ms_total += report.match_s * 1000
        s.write_ms_total += report.write_s * 1000
        s.last_frame_stamp = t
        self.frames.append((message.partition, report))
        return report

    async def _hold_lease(self, partition: str) -> None:
        """Take or renew this process's lease of ``partition`` when a third of it is left.

        Raises:
            PartitionLeaseError: another process holds the partition.
        """
        if not self.store.holds(partition, time.time() + self.lease_ttl_s / 3):
            await self.store.take_lease(partition, self.lease_ttl_s)

    async def _run(self) -> None:
        unavailable = 0.0  # the current wait for the database, 0 while it answers
        while True:
            while self._queue:
                message = self._queue.popleft()
                try:
                    await self.anchor(message)
                    if unavailable:
                        log.warning(
                            "the database is back: anchoring %d held frames", self.queued + 1
                        )
                    unavailable = 0.0
                except DuplicateFrameError:
                    self.stats.duplicates += 1  # re-sent after a take-over: anchored already
                except StoreUnavailableError as exc:
                    # The database is down or restarting; nothing of the frame was applied
                    # (AnchorManager.process), so it is kept, first in line, and tried
                    # again until the database answers. New frames still queue behind it
                    # within max_queue (the oldest dropped, counted).
                    self.stats.waited += 1
                    self.stats.last_error = str(exc)
                    self._queue.appendleft(message)
                    if not unavailable:
                        log.warning("the database is unavailable (%s): holding percept frames", exc)
                    unavailable = min(unavailable * 2, _RETRY_MAX_S) if unavailable else _RETRY_S
                    await asyncio.sleep(unavailable)
                    continue
                except PartitionLeaseError as exc:
                    # Another process anchors this partition, or held it and died: keep the
                    # frame until its lease runs out (the queue bound still applies).
                    self.stats.held += 1
                    self.stats.last_error = str(exc)
                    self._queue.appendleft(message)
                    lease = self.store.lease(message.partition)
                    wait = lease.expires - time.time() if lease is not None else 0.0
                    await asyncio.sleep(min(max(wait, 0.05), self.lease_ttl_s))
                except AnchoringError as exc:
                    self.stats.failed += 1
                    self.stats.last_error = str(exc)
                    log.error("a percept frame could not be anchored: %s", exc)
                except Exception:  # a bug must not end the consumer
                    self.stats.failed += 1
                    self.stats.last_error = "internal error"
                    log.exception("anchoring a percept frame failed")
            self._idle.set()
            self._wake.clear()
            await self._wake.wait()

    @property
    def queued(self) -> int:
        """Frames waiting to be anchored."""
        return len(self._queue)

    async def drain(self) -> None:
        """Wait until every queued frame has been processed."""
        await self._idle.wait()

    async def close(self) -> None:
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._task
        self.manager.close()

    # -- wiring ------------------------------------------------------------------------------

    async def status(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{}`` → counters of the percept stream (frames, percepts, errors, timings)."""
        s = self.stats
        n = max(s.frames, 1)
        return {
            "frames": s.frames,
            "percepts": s.percepts,
            "acquired": s.acquired,
            "reacquired": s.reacquired,
            "invalid": s.invalid,
            "failed": s.failed,
            "dropped": s.dropped,
            "duplicates": s.duplicates,
            "held": s.held,
            "waited": s.waited,
            "queued": self.queued,
            "match_ms_mean": s.match_ms_total / n,
            "write_ms_mean": s.write_ms_total / n,
            "last_error": s.last_error,
            "last_frame_stamp": s.last_frame_stamp,
            "model": self.manager.model.name,
        }

    async def recent_frames(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{after?, partition?, limit?}`` → ``{frames: [{stamp, partition, outcomes:
        [{percept, symbol, action, alternatives, absorbed}], tracked, lost}], kept}``: the
        outcome of each percept (``alternatives``: the anchors an ambiguous one may just as
        well be; ``absorbed``: the young anchor merged into ``symbol``, or null) of the
        frames this process anchored, oldest first, after the stamp ``after`` (seconds), of
        the last :data:`FRAMES_KEPT`.

        Raises:
            InvalidArguments: unknown or mistyped arguments.
        """
        check_keys(args, ("after", "partition", "limit"))
        after = opt_float(args, "after", default=0.0)
        partition = opt_str(args, "partition")
        limit = opt_int(args, "limit", default=100, low=1, high=FRAMES_KEPT)
        frames = []
        for frame_partition, report in self.frames:
            if report.t <= after or (partition is not None and frame_partition != partition):
                continue
            frames.append(
                {
                    "stamp": report.t,
                    "partition": frame_partition,
                    "outcomes": [
                        {
                            "percept": o.percept,
                            "symbol": o.symbol,
                            "action": o.action.value,
                            "alternatives": list(o.alternatives),
                            "absorbed": o.absorbed,
                        }
                        for o in report.outcomes
                    ],
                    "tracked": list(report.tracked),
                    "lost": list(report.lost),
                }
            )
            if len(frames) == limit:
                break
        return {"frames": frames, "kept": len(self.frames)}

    def attach(self, hub: Hub) -> None:
        """Subscribe to :data:`TOPIC` on ``hub`` and register the services."""
        hub.advertise_topic(TOPIC, MESSAGE_TYPE, clients_may_publish=True)
        hub.add_topic_listener(TOPIC, self.on_message)
        hub.register_service(STATUS_SERVICE, STATUS_TYPE, self.status)
        hub.register_service(FRAMES_SERVICE, FRAMES_TYPE, self.recent_frames)


class _Collector(Collector):
    """The percept stream's counters for ``/metrics``."""

    def __init__(self, service: PerceptionService) -> None:
        self.service = service

    def collect(self) -> Iterator[Metric]:
        s = self.service.stats
        yield GaugeMetricFamily(
            "anchor_percept_queue", "Percept frames waiting", value=self.service.queued
        )
        yield from counters(
            (
                ("anchor_percept_frames", "Percept frames anchored", s.frames),
                ("anchor_percept_invalid", "Percept messages refused as invalid", s.invalid),
                ("anchor_percept_failed", "Percept frames that could not be anchored", s.failed),
                ("anchor_percept_dropped", "Percept frames dropped from a full queue", s.dropped),
                (
                    "anchor_percept_waited",
                    "Waits of a percept frame for the database to come back",
                    s.waited,
                ),
            )
        )


def perception_plugin(runtime: Runtime) -> PerceptionService:
    """Server plugin: anchor ``/anchoring/percepts`` into the runtime's store."""
    service = PerceptionService(runtime.store)
    service.attach(runtime.hub)
    runtime.metrics.add(_Collector(service))
    runtime.services["perception"] = service
    log.info("anchoring percepts from %s with model %s", TOPIC, service.manager.model.name)
    return service

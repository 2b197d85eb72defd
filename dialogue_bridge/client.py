"""A rosbridge v2 WebSocket client (the ``websockets`` library): service calls and topics.

What it speaks (rosbridge v2 protocol, as roslibpy and roslibjs use it):

* ``call_service`` with a unique ``id`` and dict ``args``; the matching ``service_response``
  (same ``id``) resolves the call: ``result: true`` → its ``values``; ``result: false`` →
  :class:`~dialogue_bridge.errors.ServiceCallError` with ``values`` as the message;
* ``subscribe`` / ``unsubscribe`` with ids; ``publish`` messages go to the callbacks;
* ``fragment`` messages are reassembled; ``status`` messages are logged.

Calls time out (:class:`~dialogue_bridge.errors.ServiceTimeoutError`); a lost connection
fails the calls in flight (:class:`~dialogue_bridge.errors.BridgeConnectionError`) and the
next call reconnects (with a few attempts), re-subscribing the topics.
"""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import logging
from collections.abc import Awaitable, Callable, Mapping
from dataclasses import dataclass, field
from types import TracebackType
from typing import Any, Final

import orjson
from websockets.asyncio.client import ClientConnection, connect
from websockets.exceptions import ConnectionClosed, InvalidHandshake, InvalidURI

from dialogue_bridge.errors import BridgeConnectionError, ServiceCallError, ServiceTimeoutError

log = logging.getLogger(__name__)

TopicCallback = Callable[[Mapping[str, Any]], Awaitable[None] | None]
MAX_MESSAGE: Final = 16 * 1024 * 1024


@dataclass(slots=True)
class _Fragments:
    total: int
    parts: dict[int, str] = field(default_factory=dict)


@dataclass(slots=True)
class _Subscription:
    topic: str
    msg_type: str | None
    callbacks: list[TopicCallback] = field(default_factory=list)


class RosbridgeClient:
    """An asyncio rosbridge v2 client over one WebSocket.

    Use as ``async with RosbridgeClient("ws://127.0.0.1:9090") as client:``; or call
    :meth:`connect` and :meth:`close`. Safe for concurrent calls from one event loop.
    """

    def __init__(
        self,
        url: str,
        *,
        timeout: float = 5.0,
        connect_timeout: float = 5.0,
        reconnect_attempts: int = 3,
        reconnect_delay: float = 0.2,
        id_prefix: str = "dialogue_bridge",
    ) -> None:
        self.url = url
        self.timeout = timeout
        self.connect_timeout = connect_timeout
        self.reconnect_attempts = reconnect_attempts
        self.reconnect_delay = reconnect_delay
        self.id_prefix = id_prefix
        self._ws: ClientConnection | None = None
        self._reader: asyncio.Task[None] | None = None
        self._pending: dict[str, tuple[str, asyncio.Future[Mapping[str, Any]]]] = {}
        self._fragments: dict[str, _Fragments] = {}
        self._subscriptions: dict[str, _Subscription] = {}
        self._advertised: dict[str, str] = {}  # topic → message type
        self._ids = itertools.count(1)
        self._connect_lock = asyncio.Lock()
        self._closed = False

    async def __aenter__(self) -> RosbridgeClient:
        await self.connect()
        return self

    async def __aexit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        await self.close()

    @property
    def connected(self) -> bool:
        return self._ws is not None and self._reader is not None and not self._reader.done()

    async def connect(self) -> None:
        """Open the WebSocket (retrying ``reconnect_attempts`` times).

        Raises:
            BridgeConnectionError: the server cannot be reached.
        """
        self._closed = False
        async with self._connect_lock:
            if self.connected:
                return
            last: BaseException | None = None
            for attempt in range(max(self.reconnect_attempts, 1)):
                if attempt:
                    await asyncio.sleep(self.reconnect_delay * attempt)
                try:
                    self._ws = await connect(
                        self.url,
                        open_timeout=self.connect_timeout,
                        compression=None,
                        proxy=None,
                        max_size=MAX_MESSAGE,
                        ping_interval=None,
                    )
                except (OSError, TimeoutError, InvalidHandshake, InvalidURI) as exc:
                    last = exc
                    continue
                self._reader = asyncio.create_task(self._read(self._ws))
                await self._resubscribe()
                return
            raise BridgeConnectionError(f"cannot connect to {self.url}: {last}") from last

    async def wait_closed(self) -> None:
        """Wait until the current connection is gone (closed by either side)."""
        reader = self._reader
        if reader is not None:
            with contextlib.suppress(asyncio.CancelledError):
                await asyncio.shield(reader)

    async def close(self) -> None:
        """Close the WebSocket; calls in flight fail with :class:`BridgeConnectionError`."""
        self._closed = True
        ws, reader = self._ws, self._reader
        self._ws = None
        if ws is not None:
            await ws.close()
        if reader is not None:
            reader.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await reader
        self._fail_pending(BridgeConnectionError("client closed"))

    async def call_service(
        self,
        service: str,
        args: Mapping[str, Any] | None = None,
        *,
        timeout: float | None = None,  # noqa: ASYNC109 (a per-call deadline is part of the API, as in roslibpy)
    ) -> Mapping[str, Any]:
        """Call ``service`` and return its ``values`` (rosbridge v2 §3.4.6-3.4.7).

        Raises:
            ServiceCallError: the server answered ``result: false``.
            ServiceTimeoutError: no answer within ``timeout`` (default: the client's).
            BridgeConnectionError: the connection could not be opened or was lost.
        """
        limit = self.timeout if timeout is None else timeout
        call_id = f"{self.id_prefix}:call_service:{service}:{next(self._ids)}"
        message = {
            "op": "call_service",
            "id": call_id,
            "service": service,
            "args": dict(args or {}),
        }
        loop = asyncio.get_running_loop()
        for attempt in range(2):  # one retry when the connection was found lost at send
            future: asyncio.Future[Mapping[str, Any]] = loop.create_future()
            self._pending[call_id] = (service, future)
            try:
                await self._send(message)
                break
            except BridgeConnectionError:
                self._pending.pop(call_id, None)
                if attempt:
                    raise
        try:
            return await asyncio.wait_for(asyncio.shield(future), limit)
        except TimeoutError:
            raise ServiceTimeoutError(service, limit) from None
        finally:
            self._pending.pop(call_id, None)
            if not future.done():
                future.cancel()

    async def subscribe(
        self, topic: str, callback: TopicCallback, *, msg_type: str | None = None
    ) -> None:
        """Subscribe ``callback`` to ``topic`` (kept across reconnects).

        Raises:
            BridgeConnectionError: the connection could not be opened.
        """
        sub = self._subscriptions.get(topic)
        if sub is None:
            sub = self._subscriptions[topic] = _Subscription(topic, msg_type)
            await self._send(self._subscribe_message(sub))
        sub.callbacks.append(callback)

    async def advertise(self, topic: str, msg_type: str) -> None:
        """Announce that this client publishes ``topic`` (kept across reconnects).

        Raises:
            BridgeConnectionError: the connection could not be opened.
        """
        if self._advertised.get(topic) != msg_type:
            self._advertised[topic] = msg_type
            await self._send(self._advertise_message(topic, msg_type))

    async def publish(self, topic: str, msg: Mapping[str, Any], *, msg_id: str = "") -> None:
        """Publish ``msg`` on an advertised ``topic``; a refusal arrives as a ``status``
        message, which is logged (rosbridge v2 has no reply to a publish).

        Raises:
            BridgeConnectionError: the connection could not be opened or was lost.
        """
        message: dict[str, Any] = {"op": "publish", "topic": topic, "msg": dict(msg)}
        if msg_id:
            message["id"] = msg_id
        await self._send(message)

    async def unsubscribe(self, topic: str) -> None:
        sub = self._subscriptions.pop(topic, None)
        if sub is not None and self.connected:
            await self._send({"op": "unsubscribe", "topic": topic, "id": self._sub_id(topic)})

    # -- internals ---------------------------------------------------------------------

    def _sub_id(self, topic: str) -> str:
        return f"{self.id_prefix}:subscribe:{topic}"

    def _advertise_message(self, topic: str, msg_type: str) -> dict[str, Any]:
        return {
            "op": "advertise",
            "topic": topic,
            "type": msg_type,
            "id": f"{self.id_prefix}:advertise:{topic}",
        }

    def _subscribe_message(self, sub: _Subscription) -> dict[str, Any]:
        message: dict[str, Any] = {
            "op": "subscribe",
            "topic": sub.topic,
            "id": self._sub_id(sub.topic),
        }
        if sub.msg_type:
            message["type"] = sub.msg_type
        return message

    async def _resubscribe(self) -> None:
        ws = self._ws
        if ws is None:
            return
        for sub in self._subscriptions.values():
            await ws.send(orjson.dumps(self._subscribe_message(sub)).decode())
        for topic, msg_type in self._advertised.items():
            await ws.send(orjson.dumps(self._advertise_message(topic, msg_type)).decode())

    async def _send(self, message: Mapping[str, Any]) -> None:
        if not self.connected:
            await self.connect()
        ws = self._ws
        if ws is None:
            raise BridgeConnectionError(f"not connected to {self.url}")
        try:
            await ws.send(orjson.dumps(message).decode())
        except ConnectionClosed as exc:
            await self._lost(ws, exc)
            raise BridgeConnectionError(f"connection to {self.url} lost: {exc}") from exc

    async def _lost(self, ws: ClientConnection, exc: BaseException) -> None:
        if self._ws is ws:
            self._ws = None
        self._fail_pending(BridgeConnectionError(f"connection to {self.url} lost: {exc}"))

    def _fail_pending(self, error: BridgeConnectionError) -> None:
        for _service, future in self._pending.values():
            if not future.done():
                future.set_exception(error)
        self._fragments.clear()

    async def _read(self, ws: ClientConnection) -> None:
        try:
            async for frame in ws:
                await self._dispatch(frame)
        except ConnectionClosed as exc:
            await self._lost(ws, exc)
            return
        await self._lost(ws, ConnectionError("closed by the server"))

    async def _dispatch(self, frame: str | bytes) -> None:
        try:
            message = orjson.loads(frame)
        except orjson.JSONDecodeError:
            log.warning("ignoring a non-JSON message from %s", self.url)
            return
        if not isinstance(message, dict):
            return
        op = message.get("op")
        if op == "service_response":
            self._resolve(message)
        elif op == "publish":
            await self._publish(message)
        elif op == "fragment":
            await self._fragment(message)
        elif op == "status":
            log.info("rosbridge status %s: %s", message.get("level"), message.get("msg"))

    def _resolve(self, message: Mapping[str, Any]) -> None:
        entry = self._pending.get(str(message.get("id")))
        if entry is None:
            return  # a late answer to a call that timed out
        service, future = entry
        if future.done():
            return
        values = message.get("values")
        if message.get("result", True) is False:
            text = values if isinstance(values, str) else orjson.dumps(values).decode()
            future.set_exception(ServiceCallError(service, text))
        else:
            future.set_result(values if isinstance(values, Mapping) else {})

    async def _publish(self, message: Mapping[str, Any]) -> None:
        sub = self._subscriptions.get(str(message.get("topic")))
        msg = message.get("msg")
        if sub is None or not isinstance(msg, Mapping):
            return
        for callback in list(sub.callbacks):
            try:
                result = callback(msg)
                if result is not None:
                    await result
            except Exception:  # a subscriber's bug must not kill the reader
                log.exception("topic callback for %s failed", sub.topic)

    async def _fragment(self, message: Mapping[str, Any]) -> None:
        # rosbridge v2 §3.3: fragments share an id and carry num (0-based) and total.
        frag_id, num, total, data = (
            message.get("id"),
            message.get("num"),
            message.get("total"),
            message.get("data"),
        )
        if not (isinstance(num, int) and isinstance(total, int) and isinstance(data, str)):
            return
        if not 0 <= num < total:
            return
        key = str(frag_id)
        entry = self._fragments.setdefault(key, _Fragments(total))
        entry.parts[num] = data
        if len(entry.parts) == entry.total:
            del self._fragments[key]
            await self._dispatch("".join(entry.parts[i] for i in range(entry.total)))

"""The rosbridge WebSocket endpoint: a thin Starlette/FastAPI adapter around the core.

It only does I/O: accept the connection (refusing a wrong ``?token=`` with HTTP 403 when
authentication is on), feed every text or binary frame to the connection's
:class:`~server.rosbridge.session.Session`, write the frames the session queues (in
order, from one writer task), and close the session when the client goes away. The
session checks each frame's size before parsing it.

Mount it at ``/`` like rosbridge_server::

    app.add_api_websocket_route("/", rosbridge_endpoint(hub))
    # or: app.include_router(rosbridge_router(hub))

Serve with a WebSocket ``max_size`` above ``RosbridgeConfig.max_message_size`` (uvicorn's
``ws_max_size`` defaults to 16 MiB) so that an oversize message gets the documented error
reply instead of a close from the WebSocket layer.
"""

from __future__ import annotations

import asyncio
import logging
from collections import deque
from collections.abc import Awaitable, Callable, Coroutine, MutableMapping
from typing import Any

from fastapi import APIRouter
from starlette.websockets import WebSocket

from server.rosbridge.hub import Hub
from server.rosbridge.origins import origin_allowed
from server.rosbridge.protocol import Frame
from server.rosbridge.session import Session

logger = logging.getLogger(__name__)

Endpoint = Callable[[WebSocket], Awaitable[None]]


class WebSocketTransport:
    """Queues a session's outgoing frames and writes them in order.

    Frames queued while the receive loop handles a message are written by the receive
    loop itself right after (no task switch on the hot path); frames queued at other
    times (replies of async services, topic messages) by a writer task. One of the two
    drains at a time, so the order of frames is kept.

    A client whose queue exceeds ``limit`` bytes is too slow to keep up: its queue is
    dropped and the connection closed with 1008.
    """

    def __init__(self, websocket: WebSocket, limit: int) -> None:
        self._send = websocket.send
        self._close = websocket.close
        self._limit = limit
        self._queue: deque[Frame] = deque()
        self._queued_bytes = 0
        self._closing: tuple[int, str] | None = None
        self._loop = asyncio.get_running_loop()
        self._wakeup: asyncio.Future[None] | None = None
        self._draining = False
        self._receiving = False
        self._wake_scheduled = False
        self.closed = False

    @property
    def queued_bytes(self) -> int:
        return self._queued_bytes

    def send(self, frame: Frame) -> None:
        if self._closing is not None:
            return
        self._queue.append(frame)
        self._queued_bytes += len(frame)
        if self._queued_bytes > self._limit:
            logger.info("rosbridge client too slow: %d bytes queued", self._queued_bytes)
            self._queue.clear()
            self._queued_bytes = 0
            self.close(1008, "send queue overflow: client too slow")
            return
        if not self._receiving and not self._draining and not self._wake_scheduled:
            # Deferred: a call task that queued this frame writes it itself right after
            # (spawn), and then the writer need not wake at all.
            self._wake_scheduled = True
            self._loop.call_soon(self._deferred_wake)

    def _deferred_wake(self) -> None:
        self._wake_scheduled = False
        if (self._queue or self._closing is not None) and not self._draining:
            self._wake()

    def close(self, code: int, reason: str) -> None:
        if self._closing is None:
            self._closing = (code, reason)
            if not self._draining:
                self._wake()

    def _wake(self) -> None:
        waiter = self._wakeup
        if waiter is not None and not waiter.done():
            waiter.set_result(None)

    def spawn(self, call: Coroutine[Any, Any, None]) -> asyncio.Task[None]:
        """Run a service call; the frames it queues are written from its own task."""
        return self._loop.create_task(self._run_call(call))

    async def _run_call(self, call: Coroutine[Any, Any, None]) -> None:
        await call
        if (self._queue or self._closing is not None) and not self._draining:
            try:
                await self._drain()
            except Exception as exc:  # the client went away mid-send: nothing to report
                logger.debug("rosbridge reply not written: %r", exc)
                self.closed = True

    async def handle(self, session: Session, frame: Frame) -> None:
        """Feed one frame to the session and write what it answered at once."""
        self._receiving = True
        try:
            session.receive(frame)
        finally:
            self._receiving = False
        if (self._queue or self._closing is not None) and not self._draining:
            await self._drain()

    async def _drain(self) -> None:
        self._draining = True
        try:
            queue = self._queue
            send = self._send
            while queue:
                frame = queue.popleft()
                self._queued_bytes -= len(frame)
                message: MutableMapping[str, Any]
                if type(frame) is str:
                    message = {"type": "websocket.send", "text": frame}
                else:
                    message = {"type": "websocket.send", "bytes": frame}
                await send(message)
            if self._closing is not None and not self.closed:
                self.closed = True
                code, reason = self._closing
                await self._close(code, reason)
        finally:
            self._draining = False

    async def run(self) -> None:
        """The writer task: drain frames queued outside the receive loop until closed."""
        try:
            while not self.closed:
                if (self._queue or self._closing is not None) and not self._draining:
                    await self._drain()
                    continue
                self._wakeup = self._loop.create_future()
                await self._wakeup
                self._wakeup = None
        except asyncio.CancelledError:
            raise
        except Exception as exc:  # the client went away mid-send: nothing to report
            logger.debug("rosbridge writer stopped: %r", exc)
            self.closed = True


class _ClientMistakeFilter(logging.Filter):
    """Keeps uvicorn from logging a client's invalid UTF-8 text frame as a traceback.

    uvicorn's websockets-sansio implementation closes such a connection with 1007 (as RFC
    6455 §8.1 requires) but logs it with ``logger.exception``; it is a client mistake, so
    the record is kept as one INFO line without the traceback.
    """

    def filter(self, record: logging.LogRecord) -> bool:
        if record.exc_info and "Invalid UTF-8" in str(record.msg):
            record.exc_info = None
            record.exc_text = None
            record.levelno, record.levelname = logging.INFO, "INFO"
        return True


_CLIENT_MISTAKE_FILTER = _ClientMistakeFilter()


def rosbridge_endpoint(hub: Hub) -> Endpoint:
    """The WebSocket route function serving the rosbridge protocol of ``hub``."""
    config = hub.config
    uvicorn_logger = logging.getLogger("uvicorn.error")
    if _CLIENT_MISTAKE_FILTER not in uvicorn_logger.filters:
        uvicorn_logger.addFilter(_CLIENT_MISTAKE_FILTER)

    async def rosbridge_websocket(websocket: WebSocket) -> None:
        origin = websocket.headers.get("origin")
        if not origin_allowed(origin, websocket.headers.get("host"), config.allowed_origins):
            logger.warning("refused a WebSocket from origin %r (not allowed)", origin)
            await websocket.close(code=1008)  # before accept: HTTP 403
            return
        token = websocket.query_params.get("token")
        if token is not None and config.auth_required and not hub.check_token(token):
            await websocket.close(code=1008)  # before accept: HTTP 403
            return
        await websocket.accept()
        transport = WebSocketTransport(websocket, config.send_queue_limit)
        session = hub.connect(transport, token=token)
        writer = asyncio.create_task(transport.run())
        receive = websocket.receive
        handle = transport.handle
        try:
            while True:
                message = await receive()
                kind = message["type"]
                if kind == "websocket.receive":
                    text = message.get("text")
                    await handle(
                        session, text if text is not None else (message.get("bytes") or b"")
                    )
                elif kind == "websocket.disconnect":
                    break
        except Exception as exc:  # a broken connection, not a client mistake
            logger.debug("rosbridge client %d: connection error %r", session.id, exc)
        finally:
            session.close()
            writer.cancel()

    return rosbridge_websocket


def rosbridge_router(hub: Hub, path: str = "/") -> APIRouter:
    """An APIRouter with the rosbridge WebSocket at ``path``."""
    router = APIRouter()
    router.add_api_websocket_route(path, rosbridge_endpoint(hub), name="rosbridge")
    return router

"""Process-wide rosbridge state shared by all connections.

The :class:`Hub` holds the service registry (built-in services the application registers,
services that clients advertise), the topics (types, publishers, subscribers, latched
messages), the calls relayed to client-provided services, and the introspection data
``/rosapi/*`` answers from. The application publishes on server topics with
:meth:`Hub.publish` (for example the store's change feed on ``/anchoring/anchors``).
"""

from __future__ import annotations

import asyncio
import itertools
import logging
from collections.abc import Awaitable, Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from server.rosbridge.config import RosbridgeConfig
from server.rosbridge.errors import (
    ConfigurationError,
    ServiceExistsError,
    ServiceFailedError,
    ServiceTimeoutError,
    ServiceUnavailableError,
    TooManyRequestsError,
    TopicError,
    UnknownRequestError,
    UnknownServiceError,
    UnrelayableMessageError,
)
from server.rosbridge.protocol import (
    Advertise,
    AdvertiseService,
    CallService,
    EncodingError,
    Publish,
    ServiceResponse,
    StatusLevel,
    Subscribe,
    Unadvertise,
    Unsubscribe,
    call_service_message,
    encode_json,
    normalize_name,
    same_type,
)
from server.rosbridge.subscriptions import FrameCache, SessionSubscription

if TYPE_CHECKING:
    from server.rosbridge.session import Session, Transport

logger = logging.getLogger(__name__)

ServiceHandler = Callable[[Mapping[str, Any]], Awaitable[Mapping[str, Any]] | Mapping[str, Any]]
"""A built-in service: takes the call's ``args`` and returns its ``values``.

An ``async def`` handler runs in its own task, bounded by the call's timeout. A plain
function is called on the event loop and answered at once: the fastest path, for quick
in-memory work only (it blocks every connection while it runs).

It raises :class:`~server.rosbridge.errors.ServiceFailedError` (or
:class:`~server.rosbridge.errors.InvalidArgumentsError`) for failures that are the caller's
business, or any exception the hub's ``error_mapper`` knows; anything else is reported as
an internal error and logged with its traceback.
"""

TopicListener = Callable[[Any], None]
"""Server code that receives every message on a topic, from clients and from the server."""

ErrorMapper = Callable[[BaseException], str | None]
"""Turns an application exception into the failure text for the wire, or ``None`` if it is
not one the application expects (then it is an internal error)."""


@dataclass(slots=True)
class ServiceRecord:
    """A service: built-in (``handler``) or provided by a client (``provider``)."""

    name: str
    type: str
    handler: ServiceHandler | None = None
    provider: Session | None = None
    spelling: str = ""  # as the provider advertised it: relayed calls use this spelling

    @property
    def node(self) -> str:
        return self.provider.node if self.provider is not None else ""


@dataclass(slots=True)
class TopicRecord:
    name: str
    type: str
    server_owned: bool = False
    clients_may_publish: bool = True
    latch: bool = False
    latched: Any = None
    publishers: set[Session] = field(default_factory=set)
    subscribers: dict[Session, SessionSubscription] = field(default_factory=dict)
    listeners: list[TopicListener] = field(default_factory=list)

    @property
    def unused(self) -> bool:
        return not self.server_owned and not self.publishers and not self.subscribers


@dataclass(slots=True)
class _Relay:
    """A call forwarded to the client that provides the service."""

    relay_id: str
    record: ServiceRecord
    provider: Session
    caller: Session | None
    request: CallService
    timeout: float
    timer: asyncio.TimerHandle | None = None


@dataclass(slots=True)
class HubStats:
    """Counters for ``/metrics``."""

    connections_total: int = 0
    messages_in: int = 0
    messages_out: int = 0
    calls: int = 0
    call_failures: int = 0
    protocol_errors: int = 0
    internal_errors: int = 0
    published: int = 0


@dataclass(frozen=True, slots=True)
class TopicInfo:
    name: str
    type: str
    publishers: tuple[str, ...]
    subscribers: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class ServiceInfo:
    name: str
    type: str
    node: str


class Hub:
    """State shared by all rosbridge connections of one server process.

    Args:
        config: limits and settings; the defaults of :class:`RosbridgeConfig` otherwise.
        error_mapper: turns application exceptions raised by built-in services into
            failure texts (see :data:`ErrorMapper`).
        rosapi: register the ``/rosapi/*`` introspection services.
    """

    def __init__(
        self,
        config: RosbridgeConfig | None = None,
        *,
        error_mapper: ErrorMapper | None = None,
        rosapi: bool = True,
    ) -> None:
        self.config = config or RosbridgeConfig()
        self.error_mapper = error_mapper
        self.stats = HubStats()
        self.params: dict[str, Any] = {}
        self._services: dict[str, ServiceRecord] = {}
        self._topics: dict[str, TopicRecord] = {}
        self._sessions: dict[int, Session] = {}
        self._relays: dict[str, _Relay] = {}
        self._session_ids = itertools.count(1)
        self._relay_ids = itertools.count(1)
        self._fragment_ids = itertools.count(1)
        self._error_refs = itertools.count(1)
        if rosapi:
            from server.rosbridge.rosapi import install_rosapi  # cycle

            install_rosapi(self)

    # -- application API ------------------------------------------------------------------

    def register_service(self, name: str, type: str, handler: ServiceHandler) -> None:
        """Register a built-in service.

        Raises:
            InvalidNameError: ``name`` is not a ROS name.
            ConfigurationError: a service of that name is registered already.
        """
        name = normalize_name(name)
        if name in self._services:
            raise ConfigurationError(f"service {name!r} is registered already")
        self._services[name] = ServiceRecord(name=name, type=type, handler=handler, spelling=name)

    def unregister_service(self, name: str) -> None:
        """Remove a built-in service (no-op if absent).

        Raises:
            InvalidNameError: ``name`` is not a ROS name.
        """
        name = normalize_name(name)
        record = self._services.get(name)
        if record is not None and record.handler is not None:
            del self._services[name]

    def advertise_topic(
        self,
        name: str,
        type: str,
        *,
        latch: bool = False,
        clients_may_publish: bool = False,
    ) -> None:
        """Declare a topic the server publishes on with :meth:`publish`.

        ``latch``: new subscribers get the last message at once. ``clients_may_publish``:
        clients may publish on it too (by default only the server may).

        Raises:
            InvalidNameError: ``name`` is not a ROS name.
            ConfigurationError: clients already use the topic with another type.
        """
        name = normalize_name(name)
        record = self._topics.get(name)
        if record is None:
            record = TopicRecord(name=name, type=type)
            self._topics[name] = record
        elif not same_type(record.type, type):
            raise ConfigurationError(f"topic {name!r} has type {record.type!r}, not {type!r}")
        record.type = type
        record.server_owned = True
        record.clients_may_publish = clients_may_publish
        record.latch = latch

    def add_topic_listener(self, topic: str, listener: TopicListener) -> None:
        """Call ``listener(msg)`` with every message published on ``topic`` — by clients
        and by the server — before it goes to the subscribers.

        A listener that raises rejects the message: nobody receives it, and a client that
        published it gets an error ``status`` with the text of the exception (mapped by the
        hub's ``error_mapper``, e.g. an invalid percept message names the bad field). The
        topic must have been declared with :meth:`advertise_topic` (with
        ``clients_may_publish=True`` for topics that clients feed).

        Raises:
            InvalidName: ``topic`` is not a ROS name.
            ConfigurationError: the topic was not declared with :meth:`advertise_topic`.
        """
        record = self._topics.get(normalize_name(topic))
        if record is None or not record.server_owned:
            raise ConfigurationError(f"topic {topic!r} is not advertised by the server")
        record.listeners.append(listener)

    def publish(self, topic: str, msg: Mapping[str, Any]) -> int:
        """Publish ``msg`` on a server topic; return the number of subscribed connections.

        Delivery is synchronous (frames are queued on each connection's transport), subject
        to each subscription's throttle and queue.

        Raises:
            InvalidNameError: ``topic`` is not a ROS name.
            ConfigurationError: the topic was not declared with :meth:`advertise_topic`.
            EncodingError: ``msg`` cannot be encoded as JSON.
        """
        record = self._topics.get(normalize_name(topic))
        if record is None or not record.server_owned:
            raise ConfigurationError(f"topic {topic!r} is not advertised by the server")
        return self._deliver(record, msg)

    def connect(self, transport: Transport, *, token: str | None = None) -> Session:
        """Open a session for a new connection.

        ``token`` is the shared token the client gave at the handshake (``?token=``); with
        authentication on, a valid one authenticates the session at once.
        """
        from server.rosbridge.session import Session  # cycle

        authenticated = not self.config.auth_required or (
            token is not None and self.check_token(token)
        )
        session = Session(self, transport, next(self._session_ids), authenticated=authenticated)
        self._sessions[session.id] = session
        self.stats.connections_total += 1
        return session

    def check_token(self, token: str) -> bool:
        """Whether ``token`` is the configured shared token (constant-time)."""
        from server.rosbridge.auth import token_matches

        return self.config.auth_token is not None and token_matches(token, self.config.auth_token)

    def close(self, code: int = 1001, reason: str = "server shutting down") -> None:
        """Close every connection (at server shutdown)."""
        for session in list(self._sessions.values()):
            session.transport.close(code, reason)
            session.close()

    @property
    def connections(self) -> int:
        """Number of open connections."""
        return len(self._sessions)

    # -- introspection (rosapi) -----------------------------------------------------------

    def topic_infos(self) -> list[TopicInfo]:
        infos = []
        for record in sorted(self._topics.values(), key=lambda r: r.name):
            publishers = sorted({s.node for s in record.publishers})
            if record.server_owned:
                publishers.insert(0, self.config.node_name)
            subscribers = sorted({s.node for s in record.subscribers})
            infos.append(TopicInfo(record.name, record.type, tuple(publishers), tuple(subscribers)))
        return infos

    def service_infos(self) -> list[ServiceInfo]:
        return [
            ServiceInfo(r.name, r.type, r.node or self.config.node_name)
            for r in sorted(self._services.values(), key=lambda r: r.name)
        ]

    def topic_type(self, name: str) -> str | None:
        """The type of a topic, or ``None`` if unknown. Raises InvalidNameError."""
        record = self._topics.get(normalize_name(name))
        return None if record is None else record.type

    def service_type(self, name: str) -> str | None:
        """The type of a service, or ``None`` if unknown. Raises InvalidNameError."""
        record = self._services.get(normalize_name(name))
        return None if record is None else record.type

    def node_names(self) -> list[str]:
        return [self.config.node_name, *sorted(s.node for s in self._sessions.values())]

    # -- used by sessions: services -------------------------------------------------------

    def lookup_service(self, name: str) -> ServiceRecord:
        """Raises UnknownServiceError."""
        record = self._services.get(name)
        if record is None:
            raise UnknownServiceError(name)
        return record

    def advertise_service(self, session: Session, request: AdvertiseService) -> str | None:
        """Make ``session`` the provider of a service; return a warning text if it replaced
        another client.

        Raises:
            ServiceExistsError: a built-in service has that name.
            TooManyRequestsError: the session advertises too many topics and services.
        """
        record = self._services.get(request.name)
        warning = None
        if record is not None:
            if record.handler is not None:
                raise ServiceExistsError(request.name)
            previous = record.provider
            if previous is not None and previous is not session:
                previous.provided.discard(request.name)
                warning = f"service {request.name!r} was provided by another client: replaced"
        elif session.advertisement_count >= self.config.max_advertisements:
            raise TooManyRequestsError(
                f"too many advertisements on this connection (limit "
                f"{self.config.max_advertisements})"
            )
        self._services[request.name] = ServiceRecord(
            name=request.name, type=request.type, provider=session, spelling=request.service
        )
        session.provided.add(request.name)
        return warning

    def unadvertise_service(self, session: Session, name: str) -> bool:
        """Stop ``session`` providing a service; return False if it did not provide it."""
        record = self._services.get(name)
        if record is None or record.provider is not session:
            return False
        del self._services[name]
        session.provided.discard(name)
        self._fail_relays(
            lambda r: r.record is record, f"service {name!r} was unadvertised by its provider"
        )
        return True

    def relay_call(self, caller: Session, record: ServiceRecord, request: CallService) -> None:
        """Forward a call to the client that provides the service.

        Raises:
            UnrelayableMessageError: the args cannot be re-encoded (nested too deeply).
        """
        provider = record.provider
        assert provider is not None
        relay_id = f"service_request:{record.spelling}:{next(self._relay_ids)}"
        try:
            frame = encode_json(call_service_message(relay_id, record.spelling, request.args))
        except EncodingError as exc:
            raise UnrelayableMessageError(f"args cannot be relayed: {exc}") from None
        timeout = self.config.call_timeout(request.timeout)
        relay = _Relay(relay_id, record, provider, caller, request, timeout)
        relay.timer = asyncio.get_running_loop().call_later(timeout, self._relay_timeout, relay_id)
        self._relays[relay_id] = relay
        caller.relays.add(relay_id)
        provider.send_frame(frame)

    def complete_relay(self, provider: Session, response: ServiceResponse) -> None:
        """Relay a provider's ``service_response`` back to the caller.

        Raises:
            UnknownRequestError: no call with that id is waiting for this provider.
        """
        relay = self._relays.get(response.id) if type(response.id) is str else None
        if relay is None or relay.provider is not provider:
            raise UnknownRequestError(
                f"service_response: no call with id {response.id!r} is waiting "
                "(it may have timed out)"
            )
        self._finish_relay(relay)
        caller = relay.caller
        if caller is None or caller.closed:
            return
        values = response.values
        # rosbridge_server (ROS 1 and ROS 2) never reads a provider's `result`: it fills the
        # service's response from `values`. roslibpy relies on it (the return value of an
        # `advertise` handler becomes the flag, and its own add-two-ints test returns False
        # and expects the sum). So object values always succeed; a provider fails a call by
        # `result: false` with `values` an error text (or with no values).
        if not response.result and not isinstance(values, dict):
            text = values if isinstance(values, str) and values else "service call failed"
            caller.fail_call(relay.request, ServiceFailedError(text))
            return
        values = values if values is not None else {}
        if not isinstance(values, dict):
            caller.fail_call(
                relay.request, ServiceFailedError("the service provider returned non-object values")
            )
            return
        caller.respond(relay.request, values)

    def _finish_relay(self, relay: _Relay) -> None:
        self._relays.pop(relay.relay_id, None)
        if relay.timer is not None:
            relay.timer.cancel()
        if relay.caller is not None:
            relay.caller.relays.discard(relay.relay_id)

    def _relay_timeout(self, relay_id: str) -> None:
        relay = self._relays.get(relay_id)
        if relay is None:
            return
        self._finish_relay(relay)
        if relay.caller is not None and not relay.caller.closed:
            error = ServiceTimeoutError(relay.request.name, relay.timeout)
            relay.caller.fail_call(relay.request, error)

    def _fail_relays(self, which: Callable[[_Relay], bool], reason: str) -> None:
        for relay in [r for r in self._relays.values() if which(r)]:
            self._finish_relay(relay)
            if relay.caller is not None and not relay.caller.closed:
                relay.caller.fail_call(relay.request, ServiceUnavailableError(reason))

    # -- used by sessions: topics ---------------------------------------------------------

    def advertise(self, session: Session, request: Advertise) -> None:
        """Register ``session`` as a publisher of a topic.

        Raises:
            TopicError: the topic has another type or only the server may publish on it.
            TooManyRequestsError: the session advertises too many topics and services.
        """
        record = self._topics.get(request.name)
        if record is None:
            if session.advertisement_count >= self.config.max_advertisements:
                raise TooManyRequestsError(
                    f"too many advertisements on this connection (limit "
                    f"{self.config.max_advertisements})"
                )
            record = TopicRecord(name=request.name, type=request.type)
            self._topics[request.name] = record
        else:
            self._check_client_publisher(record, request.type)
            if not record.type:
                record.type = request.type
        if request.latch:
            record.latch = True
        record.publishers.add(session)
        session.publications.add(request.name)

    def _check_client_publisher(self, record: TopicRecord, type_name: str) -> None:
        if record.server_owned and not record.clients_may_publish:
            raise TopicError(f"topic {record.name!r} is published by the server only")
        if not same_type(record.type, type_name):
            raise TopicError(f"topic {record.name!r} has type {record.type!r}, not {type_name!r}")

    def unadvertise(self, session: Session, request: Unadvertise) -> bool:
        """Remove ``session`` as a publisher; False if it was not one."""
        record = self._topics.get(request.name)
        if record is None or session not in record.publishers:
            return False
        record.publishers.discard(session)
        session.publications.discard(request.name)
        self._drop_if_unused(record)
        return True

    def publish_from(self, session: Session, request: Publish) -> None:
        """Publish a client's message to every subscriber (the sender too, as in ROS).

        Raises:
            TopicError: the topic is not advertised, or only the server may publish on it.
            UnrelayableMessageError: the message cannot be re-encoded (nested too deeply).
        """
        record = self._topics.get(request.name)
        if record is None:
            raise TopicError(
                f"publish: topic {request.name!r} is not advertised (send advertise first)"
            )
        if session not in record.publishers:
            # rosbridge registers an implicit publisher on publish.
            self._check_client_publisher(record, "")
            record.publishers.add(session)
            session.publications.add(request.name)
        if request.latch:
            record.latch = True
        try:
            self._deliver(record, request.msg)
        except EncodingError as exc:
            raise UnrelayableMessageError(f"publish: msg cannot be relayed: {exc}") from None

    def _deliver(self, record: TopicRecord, msg: Any) -> int:
        if record.latch:
            record.latched = msg
        self.stats.published += 1
        # Listeners may reject a message by raising: a client's publish then gets an error
        # status (through the session's one error path) and no subscriber sees it.
        for listener in record.listeners:
            listener(msg)
        cache: FrameCache = {}
        subscribers = record.subscribers
        if len(subscribers) == 1:
            for subscription in subscribers.values():
                subscription.offer(msg, cache)
            return 1
        for subscription in tuple(subscribers.values()):
            subscription.offer(msg, cache)
        return len(subscribers)

    def subscribe(self, session: Session, request: Subscribe) -> SessionSubscription:
        """Add or update a subscription of ``session``.

        Raises:
            TopicError: the topic exists with another type.
            TooManyRequestsError: the session has too many subscriptions.
        """
        record = self._topics.get(request.name)
        if record is not None and request.type and not same_type(record.type, request.type):
            raise TopicError(
                f"topic {request.name!r} has type {record.type!r}, not {request.type!r}"
            )
        subscription = session.subscriptions.get(request.name)
        if (subscription is None or request.id not in subscription.entries) and (
            session.subscription_count >= self.config.max_subscriptions
        ):
            raise TooManyRequestsError(
                f"too many subscriptions on this connection (limit {self.config.max_subscriptions})"
            )
        if record is None:
            record = TopicRecord(name=request.name, type=request.type or "")
            self._topics[request.name] = record
        elif not record.type and request.type:
            record.type = request.type
        if subscription is None:
            subscription = SessionSubscription(session, request.name)
            session.subscriptions[request.name] = subscription
            record.subscribers[session] = subscription
        return subscription

    def latched(self, name: str) -> Any:
        """The latched message of a topic, or ``None``."""
        record = self._topics.get(name)
        return None if record is None else record.latched

    def unsubscribe(self, session: Session, request: Unsubscribe) -> bool:
        """Remove one subscription id (or all of the session's if ``id`` is absent)."""
        subscription = session.subscriptions.get(request.name)
        if subscription is None:
            return False
        if request.id is None:
            subscription.entries.clear()
            subscription.cancel()
        elif not subscription.remove(request.id):
            return False
        if not subscription.entries:
            self._drop_subscription(session, request.name)
        return True

    def _drop_subscription(self, session: Session, name: str) -> None:
        subscription = session.subscriptions.pop(name, None)
        if subscription is not None:
            subscription.cancel()
        record = self._topics.get(name)
        if record is not None:
            record.subscribers.pop(session, None)
            self._drop_if_unused(record)

    def _drop_if_unused(self, record: TopicRecord) -> None:
        if record.unused:
            self._topics.pop(record.name, None)

    # -- connection life ------------------------------------------------------------------

    def disconnect(self, session: Session) -> None:
        """Remove everything a closed session registered; fail calls waiting on it."""
        self._sessions.pop(session.id, None)
        for name in list(session.subscriptions):
            self._drop_subscription(session, name)
        for name in list(session.publications):
            record = self._topics.get(name)
            if record is not None:
                record.publishers.discard(session)
                self._drop_if_unused(record)
        session.publications.clear()
        for name in list(session.provided):
            service = self._services.get(name)
            if service is not None and service.provider is session:
                del self._services[name]
        self._fail_relays(
            lambda r: r.provider is session, "the client that provides the service disconnected"
        )
        session.provided.clear()
        for relay_id in list(session.relays):
            relay = self._relays.get(relay_id)
            if relay is not None:
                relay.caller = None  # the provider's answer will be dropped
        session.relays.clear()

    # -- helpers --------------------------------------------------------------------------

    def next_fragment_id(self, prefix: str) -> str:
        return f"{prefix}:{next(self._fragment_ids)}"

    def describe_error(self, exc: BaseException) -> tuple[str, bool]:
        """The wire text for an error and whether it is a server bug.

        Protocol and service errors carry their own text; other exceptions go through the
        application's ``error_mapper``; what it does not know is an internal error.
        """
        from server.rosbridge.errors import ProtocolError, ServiceError

        if isinstance(exc, ProtocolError | ServiceError):
            return str(exc), False
        if self.error_mapper is not None and not isinstance(exc, EncodingError):
            try:
                text = self.error_mapper(exc)
            except Exception:
                logger.exception("the rosbridge error mapper failed")
                text = None
            if text is not None:
                return text, False
        return f"internal server error (reference E{next(self._error_refs)})", True

    def log_bug(self, what: str) -> None:
        logger.exception("rosbridge: %s", what)
        self.stats.internal_errors += 1

    def status_all(self, level: StatusLevel, text: str) -> None:
        """Send a status message to every connection (subject to each one's level)."""
        for session in list(self._sessions.values()):
            session.status(level, text, None)

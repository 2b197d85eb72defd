"""Limits and settings of the rosbridge core, with their defaults."""

from __future__ import annotations

from dataclasses import dataclass

from server.rosbridge.errors import ConfigurationError
from server.rosbridge.origins import ANY, normalize_origin
from server.rosbridge.protocol import StatusLevel

MIB = 1024 * 1024


@dataclass(frozen=True, slots=True)
class RosbridgeConfig:
    """Settings of the rosbridge core. Every limit applies per connection unless noted.

    Attributes:
        max_message_size: largest incoming frame, and largest reassembled fragmented
            message, in bytes. Checked before parsing.
        fragment_timeout: seconds an incomplete fragmented message is kept.
        max_fragments: largest ``total`` of one fragmented message.
        max_fragmented_messages: incomplete fragmented messages kept at once.
        fragment_buffer_size: characters of incomplete fragments kept at once.
        service_timeout: seconds a call waits when its ``call_service`` has no
            ``timeout``; applies to built-in and client-provided services.
        max_service_timeout: upper bound for a client's ``timeout``; a non-positive
            ``timeout`` (roslibjs: "no timeout") means this bound.
        max_pending_calls: calls in flight per connection.
        max_subscriptions: subscriptions (distinct ids) per connection.
        max_advertisements: topics plus services a connection may advertise.
        status_level: initial ``set_level`` of a connection.
        auth_token: ``None``: no authentication (the default). A string turns
            authentication on: clients connect with ``?token=TOKEN``, or send
            ``{"op": "auth", "mac": TOKEN}``, or a rosauth MAC computed with TOKEN as
            the secret. Until then every op but ``auth`` is refused.
        auth_max_failures: failed ``auth`` ops before the connection is closed.
        auth_time_window: seconds a rosauth MAC's ``t`` may differ from the server clock.
        send_queue_limit: bytes queued for a slow client before it is disconnected
            (enforced by the WebSocket adapter).
        allowed_origins: web origins besides the server's own whose pages may open a
            WebSocket (``*``: any); clients that send no ``Origin`` are always let in
            (:mod:`server.rosbridge.origins`, enforced by the WebSocket adapter).
        node_name: the node name the server reports in ``/rosapi/nodes``.
    """

    max_message_size: int = 4 * MIB
    fragment_timeout: float = 30.0
    max_fragments: int = 10_000
    max_fragmented_messages: int = 16
    fragment_buffer_size: int = 8 * MIB
    service_timeout: float = 10.0
    max_service_timeout: float = 300.0
    max_pending_calls: int = 256
    max_subscriptions: int = 1024
    max_advertisements: int = 256
    status_level: StatusLevel = StatusLevel.ERROR
    auth_token: str | None = None
    auth_max_failures: int = 3
    auth_time_window: float = 5.0
    send_queue_limit: int = 64 * MIB
    allowed_origins: frozenset[str] = frozenset()
    node_name: str = "/anchor_server"

    def __post_init__(self) -> None:
        positive = {
            "max_message_size": self.max_message_size,
            "fragment_timeout": self.fragment_timeout,
            "max_fragments": self.max_fragments,
            "max_fragmented_messages": self.max_fragmented_messages,
            "fragment_buffer_size": self.fragment_buffer_size,
            "service_timeout": self.service_timeout,
            "max_service_timeout": self.max_service_timeout,
            "max_pending_calls": self.max_pending_calls,
            "max_subscriptions": self.max_subscriptions,
            "max_advertisements": self.max_advertisements,
            "auth_max_failures": self.auth_max_failures,
            "auth_time_window": self.auth_time_window,
            "send_queue_limit": self.send_queue_limit,
        }
        for name, value in positive.items():
            if value <= 0:
                raise ConfigurationError(f"{name} must be positive, got {value}")
        if self.auth_token is not None and not self.auth_token:
            raise ConfigurationError("auth_token must be None (off) or a non-empty string")
        for origin in self.allowed_origins:
            if origin != ANY and normalize_origin(origin) != origin:
                raise ConfigurationError(
                    f"allowed origin {origin!r} is not of the form scheme://host[:port] "
                    f"(lower case, no path; or '*')"
                )

    @property
    def auth_required(self) -> bool:
        return self.auth_token is not None

    def call_timeout(self, requested: float | None) -> float:
        """The timeout for a call that asked for ``requested`` seconds (or nothing)."""
        if requested is None:
            return self.service_timeout
        if requested <= 0:
            return self.max_service_timeout
        return min(requested, self.max_service_timeout)

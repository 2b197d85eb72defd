"""The Origin check of the WebSocket handshake (cross-site WebSocket hijacking)."""

from __future__ import annotations

import pytest

from server.rosbridge.config import RosbridgeConfig
from server.rosbridge.errors import ConfigurationError
from server.rosbridge.origins import ANY, normalize_origin, origin_allowed


@pytest.mark.parametrize(
    ("origin", "host", "allowed", "ok"),
    [
        (None, "robot:9090", frozenset(), True),  # not a browser
        ("http://robot:9090", "robot:9090", frozenset(), True),  # the server's own /ui
        ("HTTP://Robot:9090", "robot:9090", frozenset(), True),
        ("https://robot", "robot:443", frozenset(), True),  # default ports
        ("http://evil.example", "robot:9090", frozenset(), False),
        ("http://robot:8080", "robot:9090", frozenset(), False),  # another port, another site
        ("null", "robot:9090", frozenset(), False),  # sandboxed page, file://
        ("http://ops.example", "robot:9090", frozenset({"http://ops.example"}), True),
        ("http://ops.example:80", "robot:9090", frozenset({"http://ops.example"}), True),
        ("http://evil.example", "robot:9090", frozenset({ANY}), True),
        ("junk", None, frozenset(), False),
    ],
)
def test_who_may_open_a_websocket(
    origin: str | None, host: str | None, allowed: frozenset[str], ok: bool
) -> None:
    assert origin_allowed(origin, host, allowed) is ok


@pytest.mark.parametrize(
    ("raw", "normal"),
    [
        ("https://Ops.Example.org:443/", "https://ops.example.org"),
        ("http://[::1]:3000", "http://[::1]:3000"),
        ("ftp://x", None),
        ("http://", None),
        ("http://x:99999", None),
    ],
)
def test_origins_are_normalised(raw: str, normal: str | None) -> None:
    assert normalize_origin(raw) == normal


def test_a_configured_origin_must_be_normalised() -> None:
    with pytest.raises(ConfigurationError, match="scheme://host"):
        RosbridgeConfig(allowed_origins=frozenset({"http://Ops.example/path"}))

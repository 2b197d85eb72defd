"""A page from another site cannot open the robot's WebSocket; the server's own page and
non-browser clients can (real server, raw handshakes with and without ``Origin``)."""

from __future__ import annotations

import json
from collections.abc import Callable

import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from tests.conftest import RunningServer


def _status(server: RunningServer, origin: str | None) -> int:
    """The handshake's HTTP status (101: opened, and then a call is answered)."""
    headers = {"Origin": origin} if origin is not None else None
    try:
        with connect(server.ws, additional_headers=headers, open_timeout=10) as ws:
            ws.send('{"op": "call_service", "id": "1", "service": "/rosapi/topics"}')
            assert json.loads(ws.recv(timeout=10))["result"] is True
            return 101
    except InvalidStatus as exc:
        return exc.response.status_code


@pytest.mark.parametrize(
    ("allowed", "origin", "opens"),
    [
        ("", None, True),
        ("", "same", True),
        ("", "http://evil.example", False),
        ("http://ops.example", "http://ops.example", True),
        ("http://ops.example", "http://evil.example", False),
        ("*", "http://evil.example", True),
    ],
)
def test_the_origin_decides_who_may_open_the_websocket(
    start_server: Callable[..., RunningServer], allowed: str, origin: str | None, opens: bool
) -> None:
    server = start_server(ANCHOR_SEED_ANCHORS="0", ROSBRIDGE_ALLOWED_ORIGINS=allowed)
    if origin == "same":
        origin = server.http
    log_start = len(server.log)
    assert _status(server, origin) == (101 if opens else 403)
    if not opens:
        assert "refused a WebSocket from origin" in "\n".join(server.log[log_start:])

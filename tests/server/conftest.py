"""Fixtures for server tests: the bad-input table and a real rosbridge server process.

The bad-input table is shared by the unit test of the core (fake transport) and the test
over a real WebSocket (``test_ws_bad_input.py``): tests that take a ``bad_case`` argument
run once per row.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import orjson
import pytest

ROOT = Path(__file__).resolve().parents[2]
TEST_APP_DIR = Path(__file__).resolve().parent / "rosbridge"

# Limits of the hub under test (unit tests and the server process alike).
BAD_INPUT_LIMITS: dict[str, Any] = {
    "max_message_size": 4096,
    "max_fragments": 100,
    "max_fragmented_messages": 2,
    "fragment_buffer_size": 3000,
}


# The WebSocket layer's own frame limit in the test server: frames above it are closed
# with 1009 by uvicorn before the core sees them; frames between max_message_size and it
# get the core's error reply.
WS_MAX_SIZE = 65536


class Prefix(str):
    """Matches any string that starts with it (for texts that quote parser positions)."""

    __slots__ = ()

    def __eq__(self, other: object) -> bool:
        return isinstance(other, str) and other.startswith(str(self))

    def __hash__(self) -> int:
        return super().__hash__()

    def __repr__(self) -> str:
        return f"Prefix({str(self)!r})"


def status(msg: str, mid: str | int | None = None) -> dict[str, Any]:
    reply: dict[str, Any] = {"op": "status", "level": "error", "msg": msg}
    if mid is not None:
        reply["id"] = mid
    return reply


def failed(mid: str | None, service: str, values: str) -> dict[str, Any]:
    reply: dict[str, Any] = {"op": "service_response", "service": service, "values": values}
    if mid is not None:
        reply["id"] = mid
    reply["result"] = False
    return reply


def j(message: Any) -> str:
    return orjson.dumps(message).decode()


def frag(fid: str, data: str, num: int, total: int) -> str:
    return j({"op": "fragment", "id": fid, "data": data, "num": num, "total": total})


@dataclass(frozen=True)
class BadInputCase:
    """Frames sent in order and the replies they get, in order."""

    name: str
    frames: tuple[str | bytes, ...]
    replies: tuple[dict[str, Any], ...]


def case(name: str, frames: Any, *replies: dict[str, Any]) -> BadInputCase:
    frames = frames if isinstance(frames, tuple) else (frames,)
    return BadInputCase(name, frames, replies)


DEEP = "[" * 1100 + "]" * 1100
DEEP_MSG = '{"d":' * 300 + "1" + "}" * 300
OVERSIZE = j({"op": "publish", "topic": "/t", "msg": {"data": "x" * 5000}})

BAD_INPUT_CASES: list[BadInputCase] = [
    case("not JSON", "hello there", status(Prefix("invalid JSON"))),
    case("empty text", "", status(Prefix("invalid JSON"))),
    case("truncated JSON", '{"op": "call_service", "id":', status(Prefix("invalid JSON"))),
    case("JSON array", "[1, 2, 3]", status("a message must be a JSON object, got an array")),
    case("JSON string", '"call_service"', status("a message must be a JSON object, got a string")),
    case("JSON number", "42", status("a message must be a JSON object, got a number")),
    case("JSON null", "null", status("a message must be a JSON object, got null")),
    case("NaN literal", '{"op": NaN}', status(Prefix("invalid JSON"))),
    case("number out of range", '{"op": "status", "x": 1e999}', status(Prefix("invalid JSON"))),
    case("byte order mark", '\ufeff{"op": "status"}', status(Prefix("invalid JSON"))),
    case("lone surrogate", '{"op": "\\ud800"}', status(Prefix("invalid JSON"))),
    case("deep nesting", DEEP, status("invalid JSON: nested too deeply")),
    case("no op", j({"id": "x"}), status("message has no 'op' field", "x")),
    case("op is a number", j({"op": 5, "id": 1}), status("field 'op' must be a string", 1)),
    case("op is null", j({"op": None}), status("message has no 'op' field")),
    case("unknown op", j({"op": "explode", "id": "u"}), status("unknown op 'explode'", "u")),
    case("very long op", j({"op": "x" * 3000}), status(Prefix("unknown op 'xxxxxxxx"))),
    case(
        "action op",
        j({"op": "send_action_goal", "id": "a", "action": "/fib"}),
        status("op 'send_action_goal' is not supported by this server", "a"),
    ),
    case(
        "png op",
        j({"op": "png", "data": "AAAA"}),
        status("op 'png' is not supported by this server"),
    ),
    case(
        "call_service without service",
        j({"op": "call_service", "id": "c"}),
        failed("c", "", "call_service: field 'service' must be a string"),
    ),
    case(
        "call_service service is a number",
        j({"op": "call_service", "id": "c", "service": 12}),
        failed("c", "", "call_service: field 'service' must be a string"),
    ),
    case(
        "call_service args is a list",
        j({"op": "call_service", "id": "c", "service": "/test/echo", "args": [1, 2]}),
        failed("c", "/test/echo", "call_service: field 'args' must be an object"),
    ),
    case(
        "call_service id is an object",
        j({"op": "call_service", "id": {"a": 1}, "service": "/test/echo"}),
        failed(None, "/test/echo", "call_service: field 'id' must be a string or a 64-bit integer"),
    ),
    case(
        "call_service id beyond 64 bits (found by the fuzz test)",
        '{"op": "call_service", "id": 1180591620717411303424, "service": "/rosapi/service_type",'
        ' "args": {"service": 5}}',
        failed(
            None,
            "/rosapi/service_type",
            "call_service: field 'id' must be a string or a 64-bit integer",
        ),
    ),
    case(
        "call_service timeout is text",
        j({"op": "call_service", "id": "c", "service": "/test/echo", "timeout": "soon"}),
        failed("c", "/test/echo", "call_service: field 'timeout' must be a number"),
    ),
    case(
        "unknown service",
        j({"op": "call_service", "id": "c", "service": "/no/such/service"}),
        failed("c", "/no/such/service", "unknown service '/no/such/service'"),
    ),
    case(
        "service name with a space",
        j({"op": "call_service", "id": "c", "service": "/bad name"}),
        failed("c", "/bad name", "invalid name '/bad name'"),
    ),
    case(
        "subscribe without topic",
        j({"op": "subscribe", "id": "s"}),
        status("subscribe: field 'topic' must be a string", "s"),
    ),
    case(
        "subscribe negative throttle_rate",
        j({"op": "subscribe", "id": "s", "topic": "/t", "throttle_rate": -5}),
        status("subscribe: field 'throttle_rate' must be an integer >= 0", "s"),
    ),
    case(
        "subscribe unknown compression",
        j({"op": "subscribe", "id": "s", "topic": "/t", "compression": "zip"}),
        status(
            "subscribe: field 'compression' must be one of 'none', 'cbor', 'png', 'cbor-raw'", "s"
        ),
    ),
    case(
        "advertise without type",
        j({"op": "advertise", "id": "a", "topic": "/t"}),
        status("advertise: field 'type' must be a string", "a"),
    ),
    case(
        "publish msg is text",
        j({"op": "publish", "id": "p", "topic": "/t", "msg": "hello"}),
        status("publish: field 'msg' must be an object", "p"),
    ),
    case(
        "publish to an unadvertised topic",
        j({"op": "publish", "id": "p", "topic": "/nobody", "msg": {}}),
        status("publish: topic '/nobody' is not advertised (send advertise first)", "p"),
    ),
    case(
        "publish on a server topic",
        j({"op": "publish", "id": "p", "topic": "/test/server_topic", "msg": {}}),
        status("topic '/test/server_topic' is published by the server only", "p"),
    ),
    case(
        "publish a message too deep to relay",
        (
            j({"op": "advertise", "topic": "/deep", "type": "x/Deep"}),
            j({"op": "subscribe", "topic": "/deep"}),
            f'{{"op":"publish","id":"p","topic":"/deep","msg":{DEEP_MSG}}}',
        ),
        status(Prefix("publish: msg cannot be relayed"), "p"),
    ),
    case(
        "set_level unknown level",
        j({"op": "set_level", "id": "l", "level": "loud"}),
        status("set_level: field 'level' must be one of 'none', 'error', 'warning', 'info'", "l"),
    ),
    case(
        "service_response for no call",
        j({"op": "service_response", "id": "nobody", "service": "/s", "values": {}}),
        status(Prefix("service_response: no call with id 'nobody' is waiting"), "nobody"),
    ),
    case(
        "service_response without id",
        j({"op": "service_response", "service": "/s", "values": {}}),
        status(Prefix("service_response: field 'id' must be")),
    ),
    case(
        "auth mac is a number",
        j({"op": "auth", "mac": 1234}),
        status("auth: field 'mac' must be a string"),
    ),
    case(
        "fragment without data",
        j({"op": "fragment", "id": "f", "num": 0, "total": 2}),
        status("fragment: field 'data' must be a string", "f"),
    ),
    case(
        "fragment index out of range",
        frag("f", "{}", 5, 2),
        status("fragment 'f': num 5 is out of range 0..1", "f"),
    ),
    case(
        "fragment total zero",
        frag("f", "{}", 0, 0),
        status("fragment: field 'total' must be an integer >= 1", "f"),
    ),
    case(
        "fragment total above the limit",
        frag("f", "{", 0, 1000),
        status("fragment 'f': total 1000 exceeds the limit of 100", "f"),
    ),
    case(
        "fragment total changes",
        (frag("f", '{"op":', 0, 3), frag("f", '"status"', 1, 4)),
        status(
            "fragment 'f': total 4 differs from 3 of the earlier fragments; message discarded", "f"
        ),
    ),
    case(
        "fragment index repeated with other data",
        (frag("f", '{"op":', 0, 3), frag("f", "[[[", 0, 3)),
        status("fragment 'f': num 0 was already received", "f"),
    ),
    case(
        "fragment flood",
        (frag("a", "{", 0, 2), frag("b", "{", 0, 2), frag("c", "{", 0, 2)),
        status("fragment 'c': too many incomplete fragmented messages (limit 2)", "c"),
    ),
    case(
        "fragments that are not JSON",
        (frag("f", "not ", 0, 2), frag("f", "json", 1, 2)),
        status(Prefix("invalid JSON"), "f"),
    ),
    case(
        "fragments larger than the message limit",
        (frag("big", "x" * 2500, 0, 3), frag("big", "x" * 2500, 1, 3)),
        status("message of 5000 bytes exceeds the limit of 4096 bytes", "big"),
    ),
    case(
        "oversize text frame",
        OVERSIZE,
        status(f"message of {len(OVERSIZE)} bytes exceeds the limit of 4096 bytes"),
    ),
    case(
        "invalid UTF-8 in a binary frame",
        b'{"op": "call_service", "service": "/test/echo\xff\xfe"}',
        status("invalid UTF-8 in message"),
    ),
    case(
        "binary garbage",
        bytes(range(256))[:64],
        status("binary frame is neither a JSON object nor a CBOR map"),
    ),
    case("broken CBOR", b"\xa2\x62op", status(Prefix("invalid CBOR"))),
]


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "bad_case" in metafunc.fixturenames:
        metafunc.parametrize("bad_case", BAD_INPUT_CASES, ids=[c.name for c in BAD_INPUT_CASES])


@pytest.fixture
def bad_input_limits() -> dict[str, Any]:
    return dict(BAD_INPUT_LIMITS)


@pytest.fixture
def bad_input_cases() -> list[BadInputCase]:
    return list(BAD_INPUT_CASES)


# -- a real server process ----------------------------------------------------------------


@dataclass(frozen=True)
class RosbridgeServer:
    """A uvicorn process serving ``tests/server/rosbridge/testapp.py``."""

    host: str
    port: int
    log: Path
    process: subprocess.Popen[bytes]

    @property
    def url(self) -> str:
        return f"ws://{self.host}:{self.port}/"

    @property
    def http(self) -> str:
        return f"http://{self.host}:{self.port}"

    def log_text(self) -> str:
        return self.log.read_text(errors="replace")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def start_rosbridge_server(
    log: Path, config: dict[str, Any] | None = None, ws: str = "websockets-sansio"
) -> RosbridgeServer:
    """Start the test app in a uvicorn process and wait until it answers."""
    port = _free_port()
    env = {
        **os.environ,
        "ROSBRIDGE_TEST_CONFIG": json.dumps(config or {}),
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    cmd = [
        sys.executable, "-m", "uvicorn", "--factory", "testapp:create_app",
        "--app-dir", str(TEST_APP_DIR), "--host", "127.0.0.1", "--port", str(port),
        "--ws", ws, "--ws-max-size", str(WS_MAX_SIZE), "--log-level", "info",
        "--no-access-log",
    ]  # fmt: skip
    process = subprocess.Popen(
        cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT
    )
    server = RosbridgeServer("127.0.0.1", port, log, process)
    assert process.stdout is not None
    handle = log.open("wb")
    for line in process.stdout:  # wait for uvicorn's "running" line, copying the log
        handle.write(line)
        handle.flush()
        if b"Uvicorn running on" in line:
            break
    else:
        handle.close()
        raise RuntimeError(f"test server exited:\n{server.log_text()}")
    threading.Thread(target=_copy, args=(process.stdout, handle), daemon=True).start()
    return server


def _copy(source: Any, handle: Any) -> None:
    with handle:
        for line in source:
            handle.write(line)
            handle.flush()


def stop_rosbridge_server(server: RosbridgeServer) -> None:
    server.process.terminate()
    try:
        server.process.wait(10)
    except subprocess.TimeoutExpired:
        server.process.kill()
        server.process.wait()


@pytest.fixture(scope="session")
def rosbridge_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RosbridgeServer]:
    """One real server (uvicorn + the rosbridge core) for the session's WebSocket tests."""
    log = tmp_path_factory.mktemp("rosbridge") / "server.log"
    server = start_rosbridge_server(log, BAD_INPUT_LIMITS)
    yield server
    stop_rosbridge_server(server)


@pytest.fixture(scope="session")
def auth_rosbridge_server(
    tmp_path_factory: pytest.TempPathFactory,
) -> Iterator[RosbridgeServer]:
    """A real server with token authentication on (token ``s3cret``)."""
    log = tmp_path_factory.mktemp("rosbridge-auth") / "server.log"
    server = start_rosbridge_server(log, {**BAD_INPUT_LIMITS, "auth_token": "s3cret"})
    yield server
    stop_rosbridge_server(server)

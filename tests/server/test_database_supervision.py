"""The embedded database killed under load (issue 13, item 1).

A server started as ``make run`` starts it (no ``MONGODB_URI``: its own FerretDB) serves a
REST writer and a percept stream published by a roslibpy client; its FerretDB is killed
with SIGKILL mid-stream. The server must restart it, refuse writes meanwhile with 503 (never
201), hold the percept frames and anchor them after the recovery, and lose nothing it
acknowledged: checked after a full restart of server and database on the same data.
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import pytest
import roslibpy

from anchoring.perception.messages import MESSAGE_TYPE, TOPIC, encode_message
from anchoring.store.embedded import free_port, launcher_path
from tests.anchoring.management.conftest import make_percept
from tests.conftest import RunningServer, launch_server
from tests.server.feed import Feed, call

pytestmark = pytest.mark.slow

T0 = 1_700_000_000.0
COLORS = ("red", "blue", "green")
OBJECTS = [make_percept(position=(0.3 * k, 0.0, 0.8), color=c) for k, c in enumerate(COLORS)]


def _ferretdb_pid(db_port: int) -> int:
    """The FerretDB launcher process listening on ``db_port`` (the server's child)."""
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if (
            cmdline
            and cmdline[0].endswith(b"ferretdb-launcher")
            and (f"127.0.0.1:{db_port}".encode() in cmdline)
        ):
            return int(entry.name)
    raise AssertionError(f"no FerretDB process on port {db_port}")


@dataclass
class Own:
    """A server with its own embedded database, on the data under ``var``."""

    var: Path
    db_port: int
    servers: list[RunningServer] = field(default_factory=list)

    def start(self) -> RunningServer:
        server = launch_server(
            None, "anchors", ANCHOR_VAR_DIR=str(self.var), ANCHOR_DB_PORT=str(self.db_port),
            ANCHOR_FERRETDB_LAUNCHER=str(launcher_path()), ANCHOR_SEED_ANCHORS="0",
            ANCHOR_DB_TIMEOUT="2",
        )  # fmt: skip
        self.servers.append(server)
        return server


@pytest.fixture
def own(tmp_path: Path) -> Iterator[Own]:
    own = Own(tmp_path / "var", free_port())
    yield own
    for server in own.servers:
        server.stop()


class Writer(threading.Thread):
    """Creates anchors over REST until stopped; keeps every reply's status and symbol."""

    def __init__(self, url: str) -> None:
        super().__init__(daemon=True)
        self.url = url
        self.replies: list[tuple[int, str | None]] = []
        self.stop = threading.Event()
        self.acked = threading.Condition()
        self.done = False

    def run(self) -> None:
        with httpx.Client(timeout=30) as client:
            k = 0
            while not self.stop.is_set():
                k += 1
                body = {"class": "cup", "color": "white", "size": "small",
                        "position": {"x": 0.01 * k, "y": 1.0, "z": 0.8}}  # fmt: skip
                reply = client.post(f"{self.url}/anchors", json=body)
                ok = reply.status_code == 201
                symbol = reply.json()["symbol"] if ok else reply.text[:300]
                with self.acked:
                    self.replies.append((reply.status_code, symbol))
                    self.acked.notify_all()
                if reply.status_code not in (201, 503):
                    break  # a bug of the test or of the server: stop, the test fails
        with self.acked:
            self.done = True
            self.acked.notify_all()

    def wait_acked(self, n: int, timeout: float = 120) -> None:
        with self.acked:
            self.acked.wait_for(lambda: len(self.symbols()) >= n or self.done, timeout)
            assert len(self.symbols()) >= n, self.refusals()

    def symbols(self) -> list[str]:
        return [s for code, s in self.replies if code == 201 and s is not None]

    def refusals(self) -> list[tuple[int, str | None]]:
        return [(code, text) for code, text in self.replies if code != 201]


def _metric(server: RunningServer, name: str) -> float:
    text = httpx.get(f"{server.http}/metrics", timeout=10).text
    line = next(x for x in text.splitlines() if x.startswith(name + " "))
    return float(line.split()[1])


def test_a_killed_database_is_restarted_and_nothing_acknowledged_is_lost(own: Own) -> None:
    server = own.start()
    client = roslibpy.Ros(host="127.0.0.1", port=server.port)
    client.run(timeout=20)
    feed = Feed(client)
    topic = roslibpy.Topic(client, TOPIC, MESSAGE_TYPE)
    writer = Writer(server.http)
    writer.start()
    stamps = [T0 + 0.1 * k for k in range(60)]
    try:
        for t in stamps[:20]:
            topic.publish(roslibpy.Message(encode_message(OBJECTS, stamp=t, frame_id="map")))
        writer.wait_acked(10)
        log_mark = len(server.log)
        os.kill(_ferretdb_pid(own.db_port), signal.SIGKILL)
        for t in stamps[20:40]:  # published while the database is down or coming back
            topic.publish(roslibpy.Message(encode_message(OBJECTS, stamp=t, frame_id="map")))
        server.wait_for_log("the embedded FerretDB is back", after=log_mark, timeout=60)
        acked_before = len(writer.symbols())
        writer.wait_acked(acked_before + 10)
        for t in stamps[40:]:
            topic.publish(roslibpy.Message(encode_message(OBJECTS, stamp=t, frame_id="map")))

        def last_frame_anchored(messages: list[dict[str, Any]]) -> bool:
            return any(
                m["anchor"] and abs(m["anchor"]["last_seen"] - stamps[-1]) < 1e-6 for m in messages
            )

        feed.wait_for(last_frame_anchored, timeout=120)
    finally:
        writer.stop.set()
        writer.join(60)
    status = call(client, "/anchoring/perception/status", {})
    client.close()

    # refused while down, with the reason; never a 500 nor a 201 that is lost later
    assert {code for code, _ in writer.refusals()} <= {503}, writer.refusals()
    assert (status["frames"], status["failed"], status["dropped"]) == (len(stamps), 0, 0)
    assert _metric(server, "anchor_database_exits_total") == 1
    assert _metric(server, "anchor_database_restarts_total") == 1
    assert _metric(server, "anchor_database_up") == 1
    assert httpx.get(f"{server.http}/health", timeout=10).status_code == 200
    percept_anchors = {m["symbol"] for m in feed.messages if m["anchor"]}
    acknowledged = writer.symbols()

    # everything acknowledged is in the database: a new server on the same data has it
    server.stop()
    again = own.start()
    for symbol in [*acknowledged, *sorted(percept_anchors)]:
        reply = httpx.get(f"{again.http}/anchors/{symbol}", timeout=10)
        assert reply.status_code == 200, (symbol, reply.text)
    anchored = httpx.get(f"{again.http}/anchors", params={"limit": 1000}, timeout=10).json()
    seen = {a["symbol"]: a["last_seen"] for a in anchored["anchors"] if a["class"] != "cup"}
    assert len(seen) == len(OBJECTS)  # the percept stream's three objects, one anchor each
    assert max(seen.values()) == pytest.approx(stamps[-1])
    assert "Traceback" not in server.log_text() + again.log_text()

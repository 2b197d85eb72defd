"""Shared fixtures: a real MongoDB wire-protocol server and real server processes.

* ``mongo_uri`` — ``$MONGODB_URI`` if set (any MongoDB 4.4+), else an embedded FerretDB on a
  free port with its data in a temporary folder, for the whole session.
* ``database_name`` — a fresh database name per test.
* ``start_server`` — starts ``anchor-server run`` as a subprocess on a free port and waits
  until uvicorn reports that it serves (an event on its log, not a sleep).
* ``seeded_server`` — one such server for the session, on the 6830-anchor grocery space.
* ``ros`` — a factory of connected roslibpy clients (closed at teardown).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import threading
import uuid
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from anchoring.store.embedded import EmbeddedFerretDB, free_port, var_dir

REPO = Path(__file__).resolve().parents[1]
# Like the Makefile: the provisioned WordNet, before anything imports nltk.
os.environ.setdefault("NLTK_DATA", str(var_dir() / "nltk_data"))
# Real recordings nobody in this project made (README of that folder): next to the checkout.
SHARED_DATA = Path(os.environ.get("ANCHOR_SHARED_DATA", REPO.parent / "shared" / "data"))


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture(scope="session")
def mongo_uri(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    configured = os.environ.get("MONGODB_URI")
    if configured:
        yield configured
        return
    with EmbeddedFerretDB(tmp_path_factory.mktemp("ferretdb"), port=free_port()) as db:
        yield db.uri


@pytest.fixture
def ferretdb(tmp_path: Path) -> Iterator[EmbeddedFerretDB]:
    """A FerretDB of the test's own, on a free port: killing it disturbs nobody else."""
    server = EmbeddedFerretDB(tmp_path / "ferretdb", port=free_port())
    server.start()
    yield server
    server.stop()


@pytest.fixture
def database_name(request: pytest.FixtureRequest) -> str:
    # FerretDB limits database names to 63 characters of [A-Za-z0-9_-].
    stem = re.sub(r"[^A-Za-z0-9_]", "_", request.node.name)[:40]
    return f"t_{stem}_{uuid.uuid4().hex[:8]}"


@dataclass
class RunningServer:
    """An ``anchor-server`` subprocess and what it logged."""

    process: subprocess.Popen[str]
    port: int
    database: str
    mongo_uri: str
    log: list[str] = field(default_factory=list)
    ready: threading.Event = field(default_factory=threading.Event)
    logged: threading.Condition = field(default_factory=threading.Condition)

    @property
    def http(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def ws(self) -> str:
        return f"ws://127.0.0.1:{self.port}/"

    def log_text(self) -> str:
        return "\n".join(self.log)

    def wait_for_log(self, text: str, *, after: int = 0, timeout: float = 60) -> int:
        """Block until a line from number ``after`` on contains ``text``; its number.

        Raises:
            AssertionError: no such line within ``timeout`` seconds.
        """

        def found() -> int | None:
            return next((i for i in range(after, len(self.log)) if text in self.log[i]), None)

        with self.logged:
            assert self.logged.wait_for(lambda: found() is not None, timeout), (
                f"{text!r} not logged within {timeout} s:\n{self.log_text()[-3000:]}"
            )
            line = found()
        assert line is not None
        return line

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(15)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


def _pump(server: RunningServer) -> None:
    assert server.process.stdout is not None
    for line in server.process.stdout:
        with server.logged:
            server.log.append(line.rstrip("\n"))
            server.logged.notify_all()
        if "Uvicorn running on" in line:
            server.ready.set()
    server.ready.set()  # the process ended: wake the waiter, which checks the exit code


def launch_server(
    mongo_uri: str | None, database: str, port: int | None = None, /, **env: str
) -> RunningServer:
    """Start ``anchor-server run`` (on ``port``, default a free one) and wait until it serves.

    With ``mongo_uri`` ``None`` the server starts its own embedded FerretDB, as under
    ``make run`` (give it ``ANCHOR_VAR_DIR`` and ``ANCHOR_DB_PORT``).

    Raises:
        RuntimeError: the server exited or did not become ready within two minutes.
    """
    port = port if port is not None else free_port()
    environment = {
        **{k: v for k, v in os.environ.items() if k != "MONGODB_URI"},
        **({"MONGODB_URI": mongo_uri} if mongo_uri is not None else {}),
        "ANCHOR_DATABASE": database,
        "ANCHOR_PORT": str(port),
        "ANCHOR_HOST": "127.0.0.1",
        "ANCHOR_LOG_LEVEL": "info",
        "NLTK_DATA": os.environ.get("NLTK_DATA", str(var_dir() / "nltk_data")),
        "PYTHONUNBUFFERED": "1",
        **env,
    }
    process = subprocess.Popen(
        [sys.executable, "-m", "server.cli", "run"],
        env=environment,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        cwd=REPO,
    )
    server = RunningServer(process, port, database, mongo_uri or "")
    threading.Thread(target=_pump, args=(server,), daemon=True).start()
    if not server.ready.wait(120) or process.poll() is not None:
        server.stop()
        raise RuntimeError(f"anchor-server did not start:\n{server.log_text()[-4000:]}")
    return server


@pytest.fixture
def start_server(mongo_uri: str) -> Iterator[Callable[..., RunningServer]]:
    started: list[RunningServer] = []

    def start(database: str | None = None, **env: str) -> RunningServer:
        server = launch_server(mongo_uri, database or f"t_srv_{uuid.uuid4().hex[:10]}", **env)
        started.append(server)
        return server

    yield start
    for server in started:
        server.stop()


@pytest.fixture(scope="session")
def seeded_server(mongo_uri: str) -> Iterator[RunningServer]:
    server = launch_server(
        mongo_uri, f"t_seeded_{uuid.uuid4().hex[:8]}", ANCHOR_SEED_ANCHORS="6830"
    )
    yield server
    server.stop()


@pytest.fixture
def ros() -> Iterator[Callable[[RunningServer], Any]]:
    """Connected roslibpy clients. roslibpy runs one Twisted reactor per process: clients are
    closed, never ``terminate()``d, so that later tests can connect again."""
    import roslibpy

    clients: list[roslibpy.Ros] = []

    def connect(server: RunningServer) -> roslibpy.Ros:
        client = roslibpy.Ros(host="127.0.0.1", port=server.port)
        client.run(timeout=20)
        clients.append(client)
        return client

    yield connect
    for client in clients:
        client.close()

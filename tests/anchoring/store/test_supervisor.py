"""The supervisor restarts a dead embedded FerretDB, with back-off while it cannot start."""

from __future__ import annotations

import logging
import os
import signal
import socket
import threading
import time
from collections.abc import Iterator

import pytest

from anchoring.store.embedded import EmbeddedFerretDB, ping
from anchoring.store.supervisor import Supervisor


class Logged(logging.Handler):
    """Counts the supervisor's records containing ``text``; wakes waiters."""

    def __init__(self, text: str) -> None:
        super().__init__()
        self.text = text
        self.count = 0
        self.cond = threading.Condition()

    def emit(self, record: logging.LogRecord) -> None:
        if self.text in record.getMessage():
            with self.cond:
                self.count += 1
                self.cond.notify_all()

    def wait(self, n: int = 1, timeout: float = 60) -> None:
        with self.cond:
            assert self.cond.wait_for(lambda: self.count >= n, timeout), self.text


@pytest.fixture
def logged() -> Iterator[dict[str, Logged]]:
    handlers = {k: Logged(k) for k in ("is back", "failed")}
    logger = logging.getLogger("anchoring.store.supervisor")
    for h in handlers.values():
        logger.addHandler(h)
    yield handlers
    for h in handlers.values():
        logger.removeHandler(h)


def _crash(db: EmbeddedFerretDB) -> None:
    """SIGKILL the database process behind the object's back, as a crash would."""
    assert db.pid is not None
    os.kill(db.pid, signal.SIGKILL)


def _take_port(port: int) -> socket.socket:
    """Listen on ``port`` as soon as the dead process has released it."""
    for _ in range(1000):
        sock = socket.socket()
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            sock.bind(("127.0.0.1", port))
        except OSError:
            sock.close()
            time.sleep(0.001)  # the kernel is closing the dead process's socket
            continue
        sock.listen()
        return sock
    raise AssertionError(f"port {port} was not released")


def test_a_killed_database_is_restarted(
    ferretdb: EmbeddedFerretDB, logged: dict[str, Logged]
) -> None:
    with Supervisor(ferretdb, poll_s=0.05) as supervisor:
        _crash(ferretdb)
        logged["is back"].wait()
        assert ping(ferretdb.uri)
        s = supervisor.stats
        assert (s.exits, s.restarts, s.failed_starts, s.up) == (1, 1, 0, True)
        assert s.last_exit_code == -9


def test_restarts_back_off_while_the_port_is_taken(
    ferretdb: EmbeddedFerretDB, logged: dict[str, Logged]
) -> None:
    # polled slowly: the port is taken by another program before the first restart
    with Supervisor(ferretdb, poll_s=1.0, backoff_s=0.05, max_backoff_s=0.2) as supervisor:
        _crash(ferretdb)
        squatter = _take_port(ferretdb.port)
        try:
            logged["failed"].wait(2)  # two attempts refused
            assert not supervisor.stats.up
        finally:
            squatter.close()
        logged["is back"].wait()
        s = supervisor.stats
        assert (s.exits, s.restarts) == (1, 1)
        assert s.failed_starts >= 2
        assert ping(ferretdb.uri)

"""Supervision of the embedded database: restart FerretDB when it dies, with back-off.

Under ``make run`` the server starts its own FerretDB (:class:`EmbeddedFerretDB`). If that
process exits (a crash, an OOM kill, someone's ``kill -9``), nothing else would bring it
back, and the server would answer 503 for ever. :class:`Supervisor` watches the process
from a thread of its own (the server's event loop may be busy or blocked on the database
exactly then), and restarts it on the same port and data directory with exponential
back-off, as systemd's ``Restart=on-failure`` with ``RestartSec`` doubling up to a cap
would; every exit and restart is logged. Meanwhile the store's own error handling applies:
``/health`` answers 503, writes are refused with 503 (never acknowledged and lost), and the
percept consumer holds its frames; pymongo reconnects once the database answers again.
Acknowledged writes survive because FerretDB's SQLite backend has committed them.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass
from typing import Self

from anchoring.errors import DatabaseServerError
from anchoring.store.embedded import EmbeddedFerretDB

log = logging.getLogger(__name__)


@dataclass(slots=True)
class SupervisorStats:
    """What the supervisor saw (read by ``/metrics``; written by its thread only).

    Attributes:
        exits: times the database process exited on its own.
        restarts: successful restarts.
        failed_starts: restart attempts that failed (each followed by a longer wait).
        down_since: monotonic time of the last exit, ``None`` while the database runs.
        last_exit_code: the exit status of the last exit (negative: killed by a signal).
    """

    exits: int = 0
    restarts: int = 0
    failed_starts: int = 0
    down_since: float | None = None
    last_exit_code: int | None = None

    @property
    def up(self) -> bool:
        return self.down_since is None


class Supervisor:
    """Keep an :class:`EmbeddedFerretDB` running.

    Args:
        server: the started database process to watch.
        poll_s: how often the process is checked.
        backoff_s: the first wait before a restart attempt after a failed one; it doubles
            with each failure, up to ``max_backoff_s``. The first attempt is immediate.
        max_backoff_s: the longest wait between attempts.
    """

    def __init__(
        self,
        server: EmbeddedFerretDB,
        *,
        poll_s: float = 0.2,
        backoff_s: float = 0.5,
        max_backoff_s: float = 30.0,
    ) -> None:
        self.server = server
        self.poll_s = poll_s
        self.backoff_s = backoff_s
        self.max_backoff_s = max_backoff_s
        self.stats = SupervisorStats()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self) -> Self:
        """Start watching (a daemon thread)."""
        if self._thread is None:
            self._thread = threading.Thread(
                target=self._watch, name="database-supervisor", daemon=True
            )
            self._thread.start()
        return self

    def stop(self) -> None:
        """Stop watching; the database is left as it is (stop it afterwards)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None

    def __enter__(self) -> Self:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def _watch(self) -> None:
        while not self._stop.wait(self.poll_s):
            code = self.server.poll()
            if code is None:
                continue
            s = self.stats
            s.exits += 1
            s.last_exit_code = code
            s.down_since = time.monotonic()
            log.error(
                "the embedded FerretDB exited (status %s): restarting it on %s",
                code,
                self.server.uri,
            )
            self._restart()

    def _restart(self) -> None:
        s = self.stats
        wait = 0.0
        attempt = 0
        while not self._stop.wait(wait):
            attempt += 1
            try:
                self.server.start()
            except DatabaseServerError as exc:
                s.failed_starts += 1
                wait = min(self.max_backoff_s, self.backoff_s * 2 ** (attempt - 1))
                log.error(
                    "restart %d of FerretDB failed (%s); next try in %.1f s", attempt, exc, wait
                )
                continue
            down = time.monotonic() - (s.down_since or time.monotonic())
            s.restarts += 1
            s.down_since = None
            log.warning("the embedded FerretDB is back after %.1f s (attempt %d)", down, attempt)
            return

"""The embedded default database: FerretDB v1.24.2 on SQLite, run by the project's launcher.

The ``go install`` binary of FerretDB v1.24.2 panics at start, so ``tools/ferretdb`` holds a
small Go program that embeds the library package ``github.com/FerretDB/FerretDB/ferretdb``;
the Makefile builds it into ``var/bin/ferretdb-launcher``. This module starts it, waits
until it answers ``ping`` (health check), and stops it; ``anchor-db`` is its CLI::

    anchor-db start [--port 27117]   # detached; pid file and log under var/
    anchor-db status
    anchor-db stop
    anchor-db run                    # in the foreground until Ctrl-C
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Final, Self

from anchoring.errors import DatabaseServerError

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import pymongo
    from pymongo import errors as mongo_errors

DEFAULT_PORT: Final = 27117
_REPO_ROOT: Final = Path(__file__).resolve().parents[2]


def var_dir() -> Path:
    """The folder for generated data: ``$ANCHOR_VAR_DIR``, else ``var/`` of the checkout."""
    configured = os.environ.get("ANCHOR_VAR_DIR")
    if configured:
        return Path(configured)
    if (_REPO_ROOT / "pyproject.toml").exists():
        return _REPO_ROOT / "var"
    return Path.home() / ".local" / "share" / "semantic-anchor-server"


def launcher_path() -> Path:
    configured = os.environ.get("ANCHOR_FERRETDB_LAUNCHER")
    return Path(configured) if configured else var_dir() / "bin" / "ferretdb-launcher"


def build_launcher(target: Path | None = None) -> Path:
    """Build the launcher from ``tools/ferretdb`` with ``go build`` (a minute or two).

    Raises:
        DatabaseServerError: no Go toolchain, no sources, or the build failed.
    """
    target = target or launcher_path()
    source = _REPO_ROOT / "tools" / "ferretdb"
    go = shutil.which("go")
    if go is None or not (source / "main.go").exists():
        raise DatabaseServerError(
            f"the FerretDB launcher {target} is missing and cannot be built here "
            "(needs Go and the tools/ferretdb sources): run `make run` from a checkout, "
            "or set MONGODB_URI to a MongoDB server"
        )
    target.parent.mkdir(parents=True, exist_ok=True)
    print(f"building {target} (first time about 1-2 min)", file=sys.stderr)
    result = subprocess.run(
        [go, "build", "-trimpath", "-o", str(target), "."], cwd=source, check=False
    )
    if result.returncode != 0:
        raise DatabaseServerError(f"go build of the FerretDB launcher failed ({result.returncode})")
    return target


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def ping(uri: str, timeout_s: float = 1.0) -> bool:
    """Return whether a MongoDB wire-protocol server at ``uri`` answers ``ping``."""
    client: pymongo.MongoClient[dict[str, object]] = pymongo.MongoClient(
        uri, serverSelectionTimeoutMS=int(timeout_s * 1000), timeoutMS=int(timeout_s * 1000)
    )
    try:
        client.admin.command("ping")
        return True
    except mongo_errors.PyMongoError:
        return False
    finally:
        client.close()


@dataclass
class EmbeddedFerretDB:
    """One FerretDB process on SQLite files under ``data_dir`` (or on the PostgreSQL at
    ``postgresql_url``, whose queries by ``_id`` use an index: SQLite's scan).

    Use as a context manager, or call :meth:`start` and :meth:`stop`.
    """

    data_dir: Path
    port: int = DEFAULT_PORT
    host: str = "127.0.0.1"
    log_path: Path | None = None
    start_timeout_s: float = 30.0
    postgresql_url: str | None = None
    _process: subprocess.Popen[bytes] | None = None

    @property
    def uri(self) -> str:
        return f"mongodb://{self.host}:{self.port}/"

    @property
    def pid(self) -> int | None:
        return self._process.pid if self._process else None

    def start(self, *, detach: bool = False) -> Self:
        """Start the server and wait until it answers ``ping``.

        Raises:
            DatabaseServerError: the launcher is missing and cannot be built, the port is
                taken, or the server did not become healthy within ``start_timeout_s``.
        """
        launcher = launcher_path()
        if not launcher.exists():
            build_launcher(launcher)
        self.data_dir.mkdir(parents=True, exist_ok=True)
        log_path = self.log_path or self.data_dir / "ferretdb.log"
        log_path.parent.mkdir(parents=True, exist_ok=True)
        backend = (
            ["-handler", "postgresql", "-postgresql-url", self.postgresql_url]
            if self.postgresql_url
            else ["-sqlite-dir", str(self.data_dir)]
        )
        with open(log_path, "ab") as log:
            self._process = subprocess.Popen(
                [str(launcher), "-listen-addr", f"{self.host}:{self.port}", *backend],
                stdout=log,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                start_new_session=detach,
            )
        deadline = time.monotonic() + self.start_timeout_s
        while time.monotonic() < deadline:
            code = self._process.poll()
            if code is not None:
                tail = log_path.read_text(errors="replace")[-2000:]
                raise DatabaseServerError(f"FerretDB exited at start ({code}): {tail.strip()}")
            if ping(self.uri, timeout_s=0.5):
                return self
            time.sleep(0.05)
        self.stop()
        raise DatabaseServerError(
            f"FerretDB did not answer on {self.uri} within {self.start_timeout_s}s"
        )

    def poll(self) -> int | None:
        """The exit status if the started process has exited, else ``None`` (also when it
        was never started or was stopped)."""
        return self._process.poll() if self._process is not None else None

    def stop(self, timeout_s: float = 10.0) -> None:
        """Stop the server (SIGTERM, then SIGKILL after ``timeout_s``)."""
        if self._process is None:
            return
        if self._process.poll() is None:
            self._process.terminate()
            try:
                self._process.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        self._process = None

    def kill(self) -> None:
        """Kill the server abruptly (SIGKILL), as a crash would."""
        if self._process is not None:
            self._process.kill()
            self._process.wait()
            self._process = None

    def __enter__(self) -> Self:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()


# -- the anchor-db CLI -----------------------------------------------------------------------


def _pid_file() -> Path:
    return var_dir() / "ferretdb" / "ferretdb.pid"


def _read_pid() -> tuple[int, int] | None:
    try:
        pid_text, port_text = _pid_file().read_text().split()
        pid, port = int(pid_text), int(port_text)
        os.kill(pid, 0)
    except (OSError, ValueError):
        return None
    return pid, port


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="anchor-db", description="Run the embedded FerretDB (MongoDB wire protocol on SQLite)."
    )
    parser.add_argument("command", choices=["start", "stop", "status", "run"])
    parser.add_argument(
        "--port", type=int, default=int(os.environ.get("ANCHOR_DB_PORT", DEFAULT_PORT))
    )
    parser.add_argument("--data-dir", type=Path, default=None, help="default: var/ferretdb/data")
    args = parser.parse_args(argv)
    data_dir = args.data_dir or var_dir() / "ferretdb" / "data"
    running = _read_pid()

    if args.command == "status":
        if running is None:
            print("stopped")
            return 3
        pid, port = running
        healthy = ping(f"mongodb://127.0.0.1:{port}/")
        print(f"running pid {pid} on port {port} ({'healthy' if healthy else 'not answering'})")
        return 0 if healthy else 1
    if args.command == "stop":
        if running is None:
            print("not running")
            return 0
        os.kill(running[0], signal.SIGTERM)
        _pid_file().unlink(missing_ok=True)
        print(f"stopped pid {running[0]}")
        return 0
    if running is not None:
        print(f"already running: pid {running[0]} on port {running[1]}", file=sys.stderr)
        return 0 if args.command == "start" else 1
    server = EmbeddedFerretDB(data_dir, port=args.port, log_path=var_dir() / "log" / "ferretdb.log")
    try:
        server.start(detach=args.command == "start")
    except DatabaseServerError as exc:
        print(f"anchor-db: {exc}", file=sys.stderr)
        return 1
    _pid_file().parent.mkdir(parents=True, exist_ok=True)
    _pid_file().write_text(f"{server.pid} {server.port}\n")
    print(f"FerretDB ready at {server.uri} (data in {data_dir})")
    if args.command == "start":
        return 0
    with contextlib.suppress(KeyboardInterrupt):
        assert server._process is not None
        server._process.wait()
    server.stop()
    _pid_file().unlink(missing_ok=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

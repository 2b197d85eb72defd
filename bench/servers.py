"""Start a real anchor server (and its embedded FerretDB) for benchmarks.

    with anchor_server(anchors=6830) as server:
        run_load(server.url, request, clients=10, server_pid=server.pid)

Seeding a large space takes a while on FerretDB (about 0.5 ms an anchor to import and again
to load at start); the database folder is kept under ``var/bench/`` between runs, one per
(anchors, seed), so the second run only pays the load.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
import sys
import threading
import uuid
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from anchoring.store.embedded import EmbeddedFerretDB, free_port, var_dir

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True, slots=True)
class AnchorServer:
    url: str
    http: str
    pid: int
    mongo_uri: str


@contextlib.contextmanager
def anchor_server(
    *,
    anchors: int = 6830,
    seed: int = 0,
    keep_data: bool = True,
    startup_timeout: float = 3600,
    warm_up: bool = True,
) -> Iterator[AnchorServer]:
    """Run FerretDB and ``anchor-server run`` on free ports with a seeded grocery space.

    Yields once ``/health`` answers 200; ``warm_up`` also asks two semantic requests
    first (``False`` for benchmarks of first use right after the server is healthy).
    """
    data = var_dir() / "bench" / f"ferretdb-{anchors}-{seed}"
    if not keep_data and data.exists():
        shutil.rmtree(data)
    with EmbeddedFerretDB(data, port=free_port(), log_path=data.parent / "ferretdb.log") as db:
        port = free_port()
        env = {
            **os.environ,
            "MONGODB_URI": db.uri,
            "ANCHOR_DATABASE": "bench",
            "ANCHOR_PORT": str(port),
            "ANCHOR_HOST": "127.0.0.1",
            "ANCHOR_SEED_ANCHORS": str(anchors),
            "ANCHOR_SEED": str(seed),
            "ANCHOR_LOG_LEVEL": "info",
            "NLTK_DATA": os.environ.get("NLTK_DATA", str(var_dir() / "nltk_data")),
            "PYTHONUNBUFFERED": "1",
        }
        proc = subprocess.Popen(
            [sys.executable, "-m", "server.cli", "run"],
            env=env,
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        ready = threading.Event()
        lines: list[str] = []

        def pump() -> None:
            assert proc.stdout is not None
            for line in proc.stdout:
                lines.append(line)
                if "Uvicorn running on" in line:
                    ready.set()
            ready.set()  # exited: the waiter checks the return code

        threading.Thread(target=pump, daemon=True).start()
        if not ready.wait(startup_timeout) or proc.poll() is not None:
            proc.kill()
            raise RuntimeError("anchor-server did not start:\n" + "".join(lines[-50:]))
        _wait_healthy(f"http://127.0.0.1:{port}", proc, lines, startup_timeout)
        if warm_up:
            _warm_up(f"ws://127.0.0.1:{port}/")
        try:
            yield AnchorServer(
                f"ws://127.0.0.1:{port}/", f"http://127.0.0.1:{port}", proc.pid, db.uri
            )
        finally:
            proc.terminate()
            try:
                proc.wait(20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def _wait_healthy(http: str, proc: subprocess.Popen[str], lines: list[str], timeout: float) -> None:
    """Poll ``/health`` until it answers 200 (the server says it is ready).

    Raises:
        RuntimeError: the server exited, or did not become healthy within ``timeout``.
    """
    import time

    import httpx

    deadline = time.monotonic() + timeout
    while True:
        with contextlib.suppress(httpx.HTTPError):
            if httpx.get(f"{http}/health", timeout=10).status_code == 200:
                return
        if proc.poll() is not None:
            raise RuntimeError("anchor-server exited:\n" + "".join(lines[-50:]))
        if time.monotonic() > deadline:
            raise RuntimeError(f"{http}/health did not answer 200 within {timeout:g} s")
        time.sleep(0.1)


def _warm_up(url: str) -> None:
    import orjson
    from websockets.sync.client import connect

    # A word no run asked before: answering it needs WordNet itself, not the ontology that
    # an earlier run stored, so the reply comes only once the background load has finished
    # (else that load would share the cores with the first measurements).
    unheard = f"zqx{uuid.uuid4().hex[:8]}"
    with connect(url, max_size=None) as ws:
        for n, noun in enumerate(("food", unheard)):
            call = {"op": "call_service", "id": f"warm{n}", "service": "/semantic/request",
                    "args": {"noun": noun}}  # fmt: skip
            ws.send(orjson.dumps(call).decode())
            ws.recv(timeout=120)

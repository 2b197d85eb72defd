"""``schemathesis`` against the REST API's OpenAPI schema: no server errors (issue 13, item 4).

Schemathesis generates requests for every operation of ``/openapi.json`` (examples, the
schema's boundaries, then fuzzing) and checks every response: a 5xx is a server error (a
503 while the database is down would not count, but the database is up here).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.conftest import RunningServer, launch_server

pytestmark = [pytest.mark.slow, pytest.mark.timeout(900)]


@pytest.fixture(scope="module")
def server(mongo_uri: str) -> Iterator[RunningServer]:
    server = launch_server(mongo_uri, "t_openapi_fuzz", None, ANCHOR_SEED_ANCHORS="200")
    yield server
    server.stop()


def test_no_generated_request_gets_a_server_error(server: RunningServer, tmp_path: Path) -> None:
    cli = shutil.which("schemathesis", path=str(Path(sys.executable).parent))
    assert cli is not None, "schemathesis is a dev dependency: make test installs it"
    log_start = len(server.log)
    done = subprocess.run(
        [
            cli,
            "run",
            f"{server.http}/openapi.json",
            "--checks",
            "not_a_server_error",
            "--max-examples",
            "50",
            "--seed",
            "11",
            "--no-color",
        ],
        capture_output=True,
        text=True,
        timeout=800,
        check=False,
        cwd=tmp_path,
    )  # fmt: skip  (cwd: schemathesis keeps its example database there)
    report = done.stdout[-6000:] + done.stderr[-2000:]
    assert done.returncode == 0, report
    summary = done.stdout.split("SUMMARY")[-1]
    assert " passed" in summary, report
    assert "failed" not in summary, report
    assert "Traceback" not in "\n".join(server.log[log_start:])

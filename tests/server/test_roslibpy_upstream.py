"""roslibpy's own tests against the real server (issue 13: rosbridge_server compatibility).

roslibpy's source package on PyPI ships its ``tests/``. Those that need no ROS graph run here,
unchanged, against an ``anchor-server`` on the port they expect (127.0.0.1:9090):
connection handling, topics, rosapi and a service that a client both provides and calls.
The sdist of the installed roslibpy version is fetched from PyPI on first use into
``var/cache/`` (the same way ``test_ws_roslibjs.py`` installs its npm packages).
"""

from __future__ import annotations

import importlib.metadata
import re
import shutil
import socket
import subprocess
import sys
import tarfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from anchoring.store.embedded import var_dir
from tests.conftest import RunningServer, launch_server

pytestmark = pytest.mark.slow

PORT = 9090  # hard-coded by roslibpy's tests
VERSION = importlib.metadata.version("roslibpy")
TESTS = (
    "tests/ros2/test_ros.py",
    "tests/ros2/test_topic.py",
    "tests/ros2/test_rosapi.py",
    "tests/ros1/test_service.py",
)
# these two look for /rosout, a topic only a ROS graph has (the issue leaves them out)
ASK_FOR_ROSOUT = (
    "tests/ros2/test_rosapi.py::test_rosapi_topics",
    "tests/ros2/test_rosapi.py::test_rosapi_topics_blocking",
)


@pytest.fixture(scope="module")
def upstream() -> Path:
    """The unpacked sdist of the installed roslibpy."""
    root = var_dir() / "cache" / f"roslibpy-{VERSION}"
    if not (root / "tests" / "conftest.py").exists():
        downloads = var_dir() / "cache" / "sdists"
        downloads.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            [sys.executable, "-m", "pip", "download", f"roslibpy=={VERSION}", "--no-binary",
             ":all:", "--no-deps", "--quiet", "-d", str(downloads)],
            check=True, timeout=300,
        )  # fmt: skip
        archive = downloads / f"roslibpy-{VERSION}.tar.gz"
        shutil.rmtree(root, ignore_errors=True)
        with tarfile.open(archive) as tar:
            tar.extractall(root.parent, filter="data")
    return root


@pytest.fixture(scope="module")
def server_on_9090(mongo_uri: str) -> Iterator[RunningServer]:
    with socket.socket() as probe:
        if probe.connect_ex(("127.0.0.1", PORT)) == 0:
            pytest.fail(f"port {PORT} is in use (roslibpy's tests need it): stop what serves it")
    server = launch_server(mongo_uri, "t_roslibpy_upstream", PORT, ANCHOR_SEED_ANCHORS="0")
    yield server
    server.stop()


def test_roslibpy_own_tests_pass_against_the_server(
    upstream: Path, server_on_9090: RunningServer
) -> None:
    log_start = len(server_on_9090.log_text())
    deselect = [f"--deselect={t}" for t in ASK_FOR_ROSOUT]
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--rootdir",
         str(upstream), *TESTS, *deselect],
        cwd=upstream, capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip
    report = done.stdout + done.stderr
    assert done.returncode == 0, report
    passed = re.search(r"(\d+) passed", report)
    assert passed is not None, report
    # 5 connection tests, 2 topic tests, 2 rosapi tests (of 4), 2 service tests
    assert int(passed.group(1)) == 11, report
    assert "Traceback" not in server_on_9090.log_text()[log_start:]

"""roslibpy 2.1.0 (the PyPI client, Twisted) against a real server process.

Each scenario runs in its own interpreter (Twisted's reactor starts once per process):
``tests/server/rosbridge/roslibpy_scenarios.py``.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

SCRIPT = Path(__file__).resolve().parent / "rosbridge" / "roslibpy_scenarios.py"


def run_scenario(name: str, server: Any) -> dict[str, Any]:
    done = subprocess.run(
        [sys.executable, str(SCRIPT), name, server.host, str(server.port)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert isinstance(result, dict)
    return result


def test_roslibpy_calls_services_and_rosapi(rosbridge_server: Any) -> None:
    out = run_scenario("calls", rosbridge_server)
    assert out["sum"] == {"sum": 5}
    assert out["no_slash"] == {"echo": {"x": 1}}
    assert out["bad_args"] == "a and b must be integers"
    assert out["app_failure"] == "no anchor with symbol 'cup-99'"
    assert out["unknown"] == "unknown service '/no/such/service'"
    assert "/test/server_topic" in out["topics"]
    assert {"/test/add_two_ints", "/rosapi/topics", "/rosapi/services"} <= set(out["services"])
    assert out["topic_type"] == "test/Change"
    assert out["service_type"] == "test/Echo"
    assert out["time_secs"] > 1_600_000_000
    assert out["nodes"][0] == "/anchor_server"
    assert out["param"] == {"name": "tiago"}
    assert "/robot/name" in out["params"]


def test_a_service_advertised_by_roslibpy_is_called_by_another_roslibpy_client(
    rosbridge_server: Any,
) -> None:
    out = run_scenario("provide", rosbridge_server)
    assert {"/py/add", "/py/refuse"} <= set(out["services"])
    assert out["service_type"] == "test/AddTwoInts"
    assert out["relayed"] == {"sum": 9}
    assert out["provider_saw"] == [{"a": 4, "b": 5}]
    assert out["refused"] == {"sum": 2}


def test_roslibpy_publishes_subscribes_and_sees_server_changes(rosbridge_server: Any) -> None:
    out = run_scenario("topics", rosbridge_server)
    assert out["heard"] == {"data": "hello"}
    assert out["delivered"] == 1
    assert out["change_by_rest"] == {"kind": "created", "symbol": "cup-1"}
    assert out["change_by_client"] == {"kind": "updated", "symbol": "cup-1"}
    assert out["topic_type"] == "std_msgs/String"


@pytest.fixture(autouse=True)
def _no_tracebacks(rosbridge_server: Any) -> Any:
    start = len(rosbridge_server.log_text())
    yield
    assert "Traceback" not in rosbridge_server.log_text()[start:]

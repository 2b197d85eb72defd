"""roslibpy 2.1.0 scenarios against a running server, one per process.

Twisted's reactor starts once per process, so ``tests/server/test_ws_roslibpy.py`` runs
each scenario in its own interpreter::

    python roslibpy_scenarios.py SCENARIO HOST PORT

and reads the JSON object printed on the last line of stdout. Every wait is bounded and
on an event (a reply, a queue item); ordering within a connection is used to know that
the server has handled an earlier op (a round trip on the same connection).
"""

from __future__ import annotations

import json
import os
import queue
import sys
import urllib.request
from collections.abc import Callable
from typing import Any

import roslibpy

WAIT = 10.0


def connected(host: str, port: int) -> roslibpy.Ros:
    ros = roslibpy.Ros(host=host, port=port)
    ros.run(timeout=WAIT)
    return ros


def call(ros: roslibpy.Ros, name: str, args: dict[str, Any] | None = None) -> Any:
    service = roslibpy.Service(ros, name, "any/Type")
    return dict(service.call(roslibpy.ServiceRequest(args or {}), timeout=WAIT))


def call_error(ros: roslibpy.Ros, name: str, args: dict[str, Any] | None = None) -> str:
    service = roslibpy.Service(ros, name, "any/Type")
    try:
        service.call(roslibpy.ServiceRequest(args or {}), timeout=WAIT)
    except roslibpy.core.ServiceException as exc:
        return str(exc)
    return "no error"


def scenario_calls(host: str, port: int) -> dict[str, Any]:
    ros = connected(host, port)
    ros.set_param("/robot/name", {"name": "tiago"})
    out = {
        "sum": call(ros, "/test/add_two_ints", {"a": 2, "b": 3}),
        "no_slash": call(ros, "test/echo", {"x": 1}),
        "bad_args": call_error(ros, "/test/add_two_ints", {"a": "2"}),
        "app_failure": call_error(ros, "/test/app_failure"),
        "unknown": call_error(ros, "/no/such/service"),
        "topics": ros.get_topics(),
        "services": ros.get_services(),
        "topic_type": ros.get_topic_type("/test/server_topic"),
        "service_type": ros.get_service_type("/test/echo"),
        "time_secs": ros.get_time().secs,
        "nodes": ros.get_nodes(),
        "param": ros.get_param("/robot/name"),
        "params": ros.get_params(),
    }
    ros.close()
    return out


def scenario_provide(host: str, port: int) -> dict[str, Any]:
    provider = connected(host, port)
    seen: list[dict[str, Any]] = []

    def add(request: dict[str, Any], response: dict[str, Any]) -> bool:
        seen.append(dict(request))
        response["sum"] = request["a"] + request["b"]
        return True

    def refuse(request: dict[str, Any], response: dict[str, Any]) -> bool:
        response["sum"] = request["a"] + request["b"]
        return False  # as in roslibpy's own test: rosbridge_server passes the sum on anyway

    roslibpy.Service(provider, "/py/add", "test/AddTwoInts").advertise(add)
    roslibpy.Service(provider, "/py/refuse", "test/AddTwoInts").advertise(refuse)
    provider.get_services()  # a round trip: the advertisements before it are registered
    caller = connected(host, port)
    out = {
        "services": caller.get_services(),
        "service_type": caller.get_service_type("/py/add"),
        "relayed": call(caller, "/py/add", {"a": 4, "b": 5}),
        "refused": call(caller, "/py/refuse", {"a": 1, "b": 1}),
        "provider_saw": seen,
    }
    caller.close()
    provider.close()
    return out


def scenario_topics(host: str, port: int) -> dict[str, Any]:
    listener_ros = connected(host, port)
    talker_ros = connected(host, port)
    chatter: queue.Queue[dict[str, Any]] = queue.Queue()
    changes: queue.Queue[dict[str, Any]] = queue.Queue()
    roslibpy.Topic(listener_ros, "/chatter", "std_msgs/String").subscribe(chatter.put)
    roslibpy.Topic(listener_ros, "/test/server_topic", "test/Change").subscribe(changes.put)
    listener_ros.get_topics()  # round trip: both subscriptions are in place
    talker = roslibpy.Topic(talker_ros, "/chatter", "std_msgs/String")
    talker.advertise()
    talker_ros.get_topics()
    talker.publish(roslibpy.Message({"data": "hello"}))
    heard = chatter.get(timeout=WAIT)
    request = urllib.request.Request(
        f"http://{host}:{port}/test/publish",
        data=json.dumps({"kind": "created", "symbol": "cup-1"}).encode(),
        headers={"Content-Type": "application/json"},
        method="POST",
    )
    with urllib.request.urlopen(request, timeout=WAIT) as response:
        delivered = json.loads(response.read())["delivered"]
    change_by_rest = changes.get(timeout=WAIT)
    call(talker_ros, "/test/publish", {"kind": "updated", "symbol": "cup-1"})
    change_by_client = changes.get(timeout=WAIT)
    out = {
        "heard": heard,
        "delivered": delivered,
        "change_by_rest": change_by_rest,
        "change_by_client": change_by_client,
        "topic_type": talker_ros.get_topic_type("/chatter"),
    }
    listener_ros.close()
    talker_ros.close()
    return out


SCENARIOS: dict[str, Callable[[str, int], dict[str, Any]]] = {
    "calls": scenario_calls,
    "provide": scenario_provide,
    "topics": scenario_topics,
}


if __name__ == "__main__":
    name, host, port = sys.argv[1], sys.argv[2], int(sys.argv[3])
    result = SCENARIOS[name](host, port)
    print(json.dumps(result), flush=True)
    os._exit(0)  # the reactor runs in a daemon thread that is never stopped

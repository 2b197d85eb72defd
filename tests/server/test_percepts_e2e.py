"""End to end: a perceived synthetic sequence published to the running server becomes anchors.

Frames of the *twins* scenario are rendered, perceived by the real pipeline and published
by a real roslibpy client on ``/anchoring/percepts``; the server anchors them. The anchors
must be the ground-truth objects (one per object, each at its last perceived position),
visible through ``/anchoring/find``, REST and the ``/anchoring/anchors`` topic, and they
must survive a server restart (re-acquired afterwards, new symbols never reused).
"""

from __future__ import annotations

import math
import uuid
from collections.abc import Callable, Iterator
from typing import Any

import httpx
import orjson
import pytest
import roslibpy

from anchoring.perception.messages import MESSAGE_TYPE, TOPIC, encode_message
from anchoring.sim.scenarios import ScenarioFrame, build, run_scenario
from tests.conftest import RunningServer, launch_server
from tests.server.feed import Feed, call

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def frames() -> list[ScenarioFrame]:
    """The perceived frames of one twins run (rendered, segmented, measured)."""
    return list(run_scenario(build("twins", 100), seed=100))


@pytest.fixture
def servers(mongo_uri: str) -> Iterator[Callable[[str], RunningServer]]:
    started: list[RunningServer] = []

    def start(database: str) -> RunningServer:
        server = launch_server(mongo_uri, database, ANCHOR_SEED_ANCHORS="0")
        started.append(server)
        return server

    yield start
    for server in started:
        server.stop()


def publish(client: roslibpy.Ros, frames: list[ScenarioFrame], *, shift: float = 0.0) -> None:
    topic = roslibpy.Topic(client, TOPIC, MESSAGE_TYPE)
    for f in frames:
        topic.publish(
            roslibpy.Message(encode_message(f.percepts, stamp=f.t + shift, frame_id="map"))
        )


def seen_at(t: float) -> Callable[[list[dict[str, Any]]], set[str]]:
    def symbols(messages: list[dict[str, Any]]) -> set[str]:
        return {
            m["symbol"]
            for m in messages
            if m["anchor"] and abs(m["anchor"]["last_seen"] - t) < 1e-3
        }

    return symbols


def last_sightings(frames: list[ScenarioFrame]) -> dict[int, tuple[float, float, float]]:
    """Ground truth: each object's position at its last sighting."""
    out: dict[int, tuple[float, float, float]] = {}
    for f in frames:
        for p, oid in zip(f.percepts, f.labels, strict=True):
            if oid > 0:
                out[oid] = p.position
    return out


def truth_to_anchors(anchors: list[dict[str, Any]], frames: list[ScenarioFrame]) -> dict[int, str]:
    """The anchor at each object's last position; fails unless it is one-to-one."""
    mapping: dict[int, str] = {}
    for oid, pos in last_sightings(frames).items():
        near = [
            a["symbol"]
            for a in anchors
            if math.dist(pos, tuple(a["position"][k] for k in "xyz")) < 1e-3
        ]
        assert len(near) == 1, (oid, pos, near)
        mapping[oid] = near[0]
    assert len(set(mapping.values())) == len(mapping)
    return mapping


def test_percepts_become_the_ground_truth_anchors_and_survive_a_restart(
    frames: list[ScenarioFrame],
    servers: Callable[[str], RunningServer],
    ros: Callable[[RunningServer], roslibpy.Ros],
) -> None:
    database = f"t_e2e_{uuid.uuid4().hex[:10]}"
    server = servers(database)
    client = ros(server)
    feed = Feed(client)
    last = frames[-1]
    publish(client, frames)
    feed.wait_for(lambda m: len(seen_at(last.t)(m)) == len(last.percepts))

    objects = {oid for f in frames for oid in f.labels if oid > 0}
    found = call(client, "/anchoring/find", {"limit": 100}, timeout=20)
    assert found["total"] == len(objects)
    mapping = truth_to_anchors(found["anchors"], frames)
    created = [m["symbol"] for m in feed.messages if m["kind"] == "created"]
    assert sorted(created) == sorted(mapping.values())

    # the twins: two anchors of one class, told apart by position
    twins = build("twins", 100).categories()[1]
    same_class = call(client, "/anchoring/find", {"class": twins}, timeout=20)["anchors"]
    assert {a["symbol"] for a in same_class} >= {mapping[1], mapping[2]}

    rest = httpx.get(f"{server.http}/anchors", params={"limit": 100}, timeout=10).json()
    assert {a["symbol"] for a in rest["anchors"]} == set(mapping.values())
    detail = httpx.get(f"{server.http}/anchors/{mapping[1]}", timeout=10).json()
    seen_frames = sum(1 for f in frames if 1 in f.labels)
    assert len(detail["history"]) == min(seen_frames, 64)
    times = [h["t"] for h in detail["history"]]
    assert times == sorted(times)
    status = call(client, "/anchoring/perception/status", {}, timeout=20)
    assert status["frames"] == len(frames)
    assert status["invalid"] == status["failed"] == 0

    # restart: same anchors from MongoDB; new frames re-acquire them, nothing new
    server.stop()
    server = servers(database)
    client = ros(server)
    again = call(client, "/anchoring/find", {"limit": 100}, timeout=20)
    assert {a["symbol"] for a in again["anchors"]} == set(mapping.values())
    feed = Feed(client)
    shift = 30.0
    publish(client, frames[-3:], shift=shift)
    feed.wait_for(lambda m: len(seen_at(last.t + shift)(m)) == len(last.percepts))
    kinds = {m["kind"] for m in feed.messages}
    assert kinds == {"updated"}
    assert {m["symbol"] for m in feed.messages} <= set(mapping.values())
    # an object never seen before gets a fresh symbol of its class
    newcomer = last.percepts[0]
    moved = type(newcomer)(
        (newcomer.position[0] + 2.0, newcomer.position[1] + 2.0, newcomer.position[2]),
        newcomer.extent,
        newcomer.color_histogram,
        newcomer.fsum,
        newcomer.category,
        newcomer.synset,
        newcomer.probability,
        newcomer.top_k,
        newcomer.color,
        newcomer.size,
    )
    topic = roslibpy.Topic(client, TOPIC, MESSAGE_TYPE)
    t_new = last.t + shift + 0.2
    topic.publish(roslibpy.Message(encode_message([*last.percepts, moved], stamp=t_new)))
    feed.wait_for(lambda m: any(x["kind"] == "created" for x in m))
    new = [m["symbol"] for m in feed.messages if m["kind"] == "created"]
    assert len(new) == 1
    assert new[0] not in mapping.values()
    category = new[0].rsplit("-", 1)[0]
    numbers = [int(s.rsplit("-", 1)[1]) for s in mapping.values() if s.startswith(category + "-")]
    assert int(new[0].rsplit("-", 1)[1]) > max(numbers, default=0)


def _percept(**changes: Any) -> dict[str, Any]:
    percept: dict[str, Any] = {
        "class": "cup",
        "position": {"x": 0.1, "y": 0.2, "z": 0.8},
        "extent": {"x": 0.08, "y": 0.08, "z": 0.1},
        "color_histogram": [1 / 256] * 256,
        "fsum": [0.5] * 256,
    }
    percept.update(changes)
    return percept


@pytest.mark.parametrize(
    ("msg", "field"),
    [
        ({"percepts": [_percept(position={"x": 0, "y": 0})]}, "percepts[0].position"),
        ({"percepts": "none"}, "percepts"),
        ({"percepts": [_percept(extent={"x": -1, "y": 0, "z": 0})]}, "percepts[0].extent"),
        (
            {"percepts": [_percept(), _percept(color_histogram=[5.0] * 256)]},
            "percepts[1].color_histogram",
        ),
        ({"percepts": [_percept(fsum=[0.5] * 3)]}, "percepts[0].fsum"),
        ({"percepts": [_percept(color="plaid")]}, "percepts[0].color"),
    ],
)
def test_an_invalid_percept_message_is_refused_with_the_field(
    start_server: Callable[..., RunningServer], msg: dict[str, Any], field: str
) -> None:
    from websockets.sync.client import connect

    server = start_server(ANCHOR_SEED_ANCHORS="0")
    with connect(server.ws) as ws:
        ws.send(orjson.dumps({"op": "advertise", "topic": TOPIC, "type": MESSAGE_TYPE}).decode())
        ws.send(orjson.dumps({"op": "publish", "id": "p1", "topic": TOPIC, "msg": msg}).decode())
        status = orjson.loads(ws.recv(timeout=30))
        assert status["op"] == "status"
        assert status["level"] == "error"
        assert status["id"] == "p1"
        assert field in status["msg"]
        ws.send(
            orjson.dumps(
                {"op": "call_service", "id": "s", "service": "/anchoring/perception/status"}
            ).decode()
        )
        values = orjson.loads(ws.recv(timeout=30))["values"]
        assert values["invalid"] == 1
        assert values["frames"] == 0
    assert "Traceback" not in server.log_text()

"""Two server processes on one database: a client may connect to either (issue 10).

Each server is a real ``anchor-server run`` process; clients are roslibpy over the rosbridge
WebSocket and httpx over REST, as users would connect through a load balancer.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import httpx
import pytest
import roslibpy

from tests.conftest import RunningServer
from tests.server.feed import Feed, call

WAIT_S = 15.0


def heard(feed: Feed, kind: str, symbol: str) -> dict[str, Any]:
    """Wait until ``feed`` carried a ``kind`` change of ``symbol``; return it."""

    def find(messages: list[dict[str, Any]]) -> dict[str, Any] | None:
        return next((m for m in messages if m["kind"] == kind and m["symbol"] == symbol), None)

    feed.wait_for(lambda messages: find(messages) is not None, WAIT_S)
    message = find(feed.messages)
    assert message is not None
    return message


@pytest.fixture
def pair(start_server: Callable[..., RunningServer]) -> tuple[RunningServer, RunningServer]:
    database = f"t_pair_{uuid.uuid4().hex[:8]}"
    return (
        start_server(database, ANCHOR_SEED_ANCHORS="0"),
        start_server(database, ANCHOR_SEED_ANCHORS="0"),
    )


def test_a_change_made_through_one_server_reaches_the_clients_of_the_other(
    pair: tuple[RunningServer, RunningServer], ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    a, b = pair
    on_a, on_b = ros(a), ros(b)
    feed_a, feed_b = Feed(on_a), Feed(on_b)
    created = httpx.post(
        f"{a.http}/anchors",
        json={"class": "mug", "location": "shelf", "size": "small", "color": "red"},
    )
    assert created.status_code == 201, created.text
    mug = created.json()["symbol"]

    change = heard(feed_b, "created", mug)
    assert change["anchor"]["location"] == "shelf"
    found = call(on_b, "/anchoring/find", {"class": "mug"})
    assert [x["symbol"] for x in found["anchors"]] == [mug]

    # A merge through B is seen through A, and A resolves the absorbed symbol.
    other = httpx.post(
        f"{b.http}/anchors", json={"class": "mug", "size": "small", "color": "red"}
    ).json()["symbol"]
    heard(feed_a, "created", other)
    merged = call(on_b, "/anchoring/merge", {"keep": mug, "absorbed": [other]})
    assert merged["anchor"]["merged"] == [other]
    heard(feed_a, "merged", other)
    assert httpx.get(f"{a.http}/anchors/{other}").json()["symbol"] == mug

    # A delete through A is seen through B.
    assert httpx.delete(f"{a.http}/anchors/{mug}").status_code == 200
    heard(feed_b, "deleted", mug)
    assert httpx.get(f"{b.http}/anchors/{mug}").status_code == 404

    # Each process counts what it committed and what it followed (A: create and delete).
    counts = {
        server.port: {
            line.split()[0]: float(line.split()[1])
            for line in httpx.get(f"{server.http}/metrics").text.splitlines()
            if line.startswith("anchor_log_")
        }
        for server in (a, b)
    }
    assert counts[a.port]["anchor_log_commits_total"] >= 2
    assert counts[b.port]["anchor_log_followed_total"] >= 2
    assert counts[b.port]["anchor_log_revision"] >= counts[b.port]["anchor_log_followed_total"]


def test_the_two_servers_hand_out_distinct_symbols(
    pair: tuple[RunningServer, RunningServer], ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    feeds = [Feed(ros(server)) for server in pair]

    def create(server: RunningServer) -> str:
        reply = httpx.post(
            f"{server.http}/anchors",
            json={"class": "cup", "size": "small", "color": "blue"},
            timeout=30,
        )
        assert reply.status_code == 201, reply.text
        symbol: str = reply.json()["symbol"]
        return symbol

    with ThreadPoolExecutor(8) as pool:
        symbols = list(pool.map(create, [server for _ in range(20) for server in pair]))
    assert len(set(symbols)) == 40
    for server, feed in zip(pair, feeds, strict=True):
        for symbol in symbols:
            heard(feed, "created", symbol)
        listed = httpx.get(f"{server.http}/anchors", params={"class": "cup", "limit": 100})
        assert sorted(a["symbol"] for a in listed.json()["anchors"]) == sorted(symbols)


def _frame(k: int, partition: str) -> dict[str, Any]:
    """Frame ``k``: one object of its own class, a metre from the others'."""
    histogram = [0.0] * 256
    histogram[(5 * k) % 256] = 1.0
    return {
        "header": {"stamp": {"sec": 1_700_000_000 + k, "nanosec": 0}, "frame_id": "map"},
        "partition": partition,
        "percepts": [
            {
                "class": f"item{k}",
                "position": {"x": float(k), "y": 0.0, "z": 0.8},
                "extent": {"x": 0.08, "y": 0.08, "z": 0.1},
                "color_histogram": histogram,
                "fsum": [0.5] * 256,
            }
        ],
    }


def _publisher(client: roslibpy.Ros) -> roslibpy.Topic:
    topic = roslibpy.Topic(client, "/anchoring/percepts", "anchoring_msgs/PerceptArray")
    topic.advertise()
    return topic


def test_a_partition_moves_to_the_other_server_when_its_holder_dies(
    pair: tuple[RunningServer, RunningServer], ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    a, b = pair
    on_b = ros(b)
    feed_b = Feed(on_b)
    to_a, to_b = _publisher(ros(a)), _publisher(on_b)
    for k in range(1, 6):
        to_a.publish(roslibpy.Message(_frame(k, "kitchen")))
    for k in range(1, 6):
        heard(feed_b, "created", f"item{k}-1")  # A anchored them; B follows A

    # While A holds the kitchen, B keeps the kitchen's frames it receives waiting.
    for k in range(6, 9):
        to_b.publish(roslibpy.Message(_frame(k, "kitchen")))
    status: dict[str, Any] = {}
    for _ in range(100):  # each call is a round trip to B; no sleep
        status = call(on_b, "/anchoring/perception/status", {})
        if status["held"]:
            break
    assert status["held"] >= 1
    assert not any(m["symbol"] == "item6-1" for m in feed_b.messages)

    a.process.kill()  # no goodbye: the lease runs out (5 s), then B takes the kitchen over
    for k in range(6, 9):
        heard(feed_b, "created", f"item{k}-1")
    to_b.publish(roslibpy.Message(_frame(5, "kitchen")))  # a re-sent frame: not anchored again
    for _ in range(100):
        status = call(on_b, "/anchoring/perception/status", {})
        if status["duplicates"]:
            break
    assert status["duplicates"] == 1

    # Every frame was anchored exactly once: one anchor per class, observed once (the
    # tracker adds "tracked" entries while the object is out of sight).
    for k in range(1, 9):
        anchor = httpx.get(f"{b.http}/anchors/item{k}-1", params={"history_limit": 20}).json()
        observed = [h["t"] for h in anchor["history"] if h["state"] == "observed"]
        assert observed == [1_700_000_000.0 + k], (k, anchor["history"])
        listed = httpx.get(f"{b.http}/anchors", params={"class": f"item{k}"}).json()
        assert listed["total"] == 1, k

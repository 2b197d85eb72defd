"""Two server processes on one database: a client may connect to either (issue 10).

Each server is a real ``anchor-server run`` process; clients are roslibpy over the rosbridge
WebSocket and httpx over REST, as users would connect through a load balancer.
"""

from __future__ import annotations

import threading
import uuid
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import httpx
import pytest
import roslibpy

from tests.conftest import RunningServer

WAIT_S = 15.0


class Feed:
    """The ``/anchoring/anchors`` messages one server published, with a way to wait for one."""

    def __init__(self, client: roslibpy.Ros) -> None:
        self.messages: list[dict[str, Any]] = []
        self._changed = threading.Condition()
        self._topic = roslibpy.Topic(client, "/anchoring/anchors", "anchoring_msgs/AnchorChange")
        self._topic.subscribe(self._heard)

    def _heard(self, message: dict[str, Any]) -> None:
        with self._changed:
            self.messages.append(message)
            self._changed.notify_all()

    def wait_for(self, kind: str, symbol: str) -> dict[str, Any]:
        def found() -> dict[str, Any] | None:
            return next(
                (m for m in self.messages if m["kind"] == kind and m["symbol"] == symbol), None
            )

        with self._changed:
            assert self._changed.wait_for(lambda: found() is not None, WAIT_S), (kind, symbol)
        message = found()
        assert message is not None
        return message


def call(client: roslibpy.Ros, service: str, args: dict[str, Any]) -> dict[str, Any]:
    result: dict[str, Any] = roslibpy.Service(client, service, "any").call(
        roslibpy.ServiceRequest(args), timeout=10
    )
    return result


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

    heard = feed_b.wait_for("created", mug)
    assert heard["anchor"]["location"] == "shelf"
    found = call(on_b, "/anchoring/find", {"class": "mug"})
    assert [x["symbol"] for x in found["anchors"]] == [mug]

    # A merge through B is seen through A, and A resolves the absorbed symbol.
    other = httpx.post(
        f"{b.http}/anchors", json={"class": "mug", "size": "small", "color": "red"}
    ).json()["symbol"]
    feed_a.wait_for("created", other)
    merged = call(on_b, "/anchoring/merge", {"keep": mug, "absorbed": [other]})
    assert merged["anchor"]["merged"] == [other]
    feed_a.wait_for("merged", other)
    assert httpx.get(f"{a.http}/anchors/{other}").json()["symbol"] == mug

    # A delete through A is seen through B.
    assert httpx.delete(f"{a.http}/anchors/{mug}").status_code == 200
    feed_b.wait_for("deleted", mug)
    assert httpx.get(f"{b.http}/anchors/{mug}").status_code == 404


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
            feed.wait_for("created", symbol)
        listed = httpx.get(f"{server.http}/anchors", params={"class": "cup", "limit": 100})
        assert sorted(a["symbol"] for a in listed.json()["anchors"]) == sorted(symbols)

"""The running anchor server, used by real rosbridge clients (roslibpy) and over REST."""

from __future__ import annotations

import threading
import uuid
from collections.abc import Callable, Iterator
from typing import Any

import httpx
import pytest
import roslibpy

from tests.conftest import RunningServer, launch_server
from tests.server.feed import call

FIELDS = {"symbol", "class", "synset", "color", "size", "location", "room", "last_seen", "position"}


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        ({"class": "milk"}, {"class": "milk", "synset": "milk.n.01"}),
        ({"class": "Coffee Mug", "limit": 5}, {"class": "coffee_mug"}),
        ({"color": "red", "location": "fridge"}, {"color": "red", "location": "fridge"}),
        ({"synset": "pasta.n.02", "size": "medium"}, {"class": "pasta", "size": "medium"}),
        ({"room": "bathroom"}, {"room": "bathroom"}),
    ],
)
def test_find(
    seeded_server: RunningServer,
    ros: Callable[[RunningServer], roslibpy.Ros],
    args: dict[str, Any],
    expected: dict[str, str],
) -> None:
    client = ros(seeded_server)
    values = call(client, "/anchoring/find", args)
    anchors = values["anchors"]
    assert anchors, args
    assert len(anchors) <= args.get("limit", 100)
    assert values["total"] >= len(anchors)
    for anchor in anchors:
        assert anchor.keys() >= FIELDS
        assert {k: anchor[k] for k in expected} == expected
    seen = [a["last_seen"] for a in anchors]
    assert seen == sorted(seen, reverse=True)


def test_find_counts_by_location(
    seeded_server: RunningServer, ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    client = ros(seeded_server)
    values = call(client, "/anchoring/find", {"class": "milk", "counts_by": "location", "limit": 1})
    assert sum(values["counts"].values()) == values["total"]
    for location, count in values["counts"].items():
        again = call(client, "/anchoring/find", {"class": "milk", "location": location, "limit": 1})
        assert again["total"] == count


def test_find_pages_through_everything(
    seeded_server: RunningServer, ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    client = ros(seeded_server)
    total = call(client, "/anchoring/find", {"class": "apple", "limit": 1})["total"]
    symbols: list[str] = []
    for offset in range(0, total, 25):
        page = call(client, "/anchoring/find", {"class": "apple", "limit": 25, "offset": offset})
        symbols += [a["symbol"] for a in page["anchors"]]
    assert len(symbols) == len(set(symbols)) == total


@pytest.mark.parametrize(
    ("service", "args", "message"),
    [
        ("/anchoring/find", {"colour": "red"}, "unknown argument"),
        ("/anchoring/find", {"limit": "ten"}, "must be an integer"),
        ("/anchoring/find", {"limit": 10**6}, "between"),
        ("/anchoring/find", {"class": 7}, "must be a string"),
        ("/anchoring/find", {"counts_by": "flavour"}, "'counts_by' must be one of"),
        ("/anchoring/get", {}, "'symbol' is required"),
        ("/anchoring/get", {"symbol": "unicorn-1"}, "no anchor with symbol 'unicorn-1'"),
    ],
)
def test_failures_are_readable(
    seeded_server: RunningServer,
    ros: Callable[[RunningServer], roslibpy.Ros],
    service: str,
    args: dict[str, Any],
    message: str,
) -> None:
    client = ros(seeded_server)
    with pytest.raises(Exception, match=message):
        call(client, service, args)
    # The connection keeps serving.
    assert call(client, "/anchoring/stats", {})["anchors"] == 6830


def test_get_and_stats(
    seeded_server: RunningServer, ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    client = ros(seeded_server)
    anchor = call(client, "/anchoring/get", {"symbol": "milk-1", "attributes": True})["anchor"]
    assert anchor["symbol"] == "milk-1"
    assert len(anchor["history"]) == 1
    assert len(anchor["color_histogram"]) == 256
    stats = call(client, "/anchoring/stats", {})
    assert stats["anchors"] == 6830
    assert stats["categories"] == 128
    assert sum(stats["by_class"].values()) == 6830
    categories = call(client, "/anchoring/categories", {})["categories"]
    assert {c["category"] for c in categories} >= {"milk", "pasta", "detergent", "spoon"}


def test_subscriber_sees_rest_changes(
    start_server: Callable[..., RunningServer], ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    server = start_server(ANCHOR_SEED_ANCHORS="50")
    client = ros(server)
    received: list[dict[str, Any]] = []
    got = {kind: threading.Event() for kind in ("created", "deleted")}

    def on_message(message: dict[str, Any]) -> None:
        received.append(message)
        if message["kind"] in got:
            got[message["kind"]].set()

    topic = roslibpy.Topic(client, "/anchoring/anchors", "anchoring_msgs/AnchorChange")
    topic.subscribe(on_message)
    # The subscription is in place once a round trip on the same connection has completed.
    call(client, "/anchoring/stats", {})
    body = {
        "class": "coffee_mug",
        "synset": "coffee_mug.n.01",
        "color": "red",
        "size": "small",
        "location": "kitchen_table",
        "room": "kitchen",
        "position": {"x": 1, "y": 2, "z": 0.8},
    }
    created = httpx.post(f"{server.http}/anchors", json=body, timeout=10)
    assert created.status_code == 201, created.text
    symbol = created.json()["symbol"]
    assert created.headers["location"] == f"/anchors/{symbol}"
    assert got["created"].wait(10)
    # The semantic layer filled the hypernym path before the write.
    detail = httpx.get(f"{server.http}/anchors/{symbol}", timeout=10).json()
    assert "container.n.01" in detail["hypernyms"]
    assert httpx.delete(f"{server.http}/anchors/{symbol}", timeout=10).status_code == 200
    assert got["deleted"].wait(10)
    # Annotated before the write, so no hypernym update comes in between.
    assert [(m["kind"], m["symbol"]) for m in received] == [
        ("created", symbol),
        ("deleted", symbol),
    ]

    assert received[0]["anchor"]["color"] == "red"
    # Visible to other clients at once.
    found = call(
        ros(server), "/anchoring/find", {"class": "coffee_mug", "color": "red", "size": "small"}
    )
    assert symbol not in [a["symbol"] for a in found["anchors"]]


def test_client_advertised_service_is_relayed(
    seeded_server: RunningServer, ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    provider, caller = ros(seeded_server), ros(seeded_server)

    def handler(request: dict[str, Any], response: dict[str, Any]) -> bool:
        response["sum"] = request["a"] + request["b"]
        return True

    service = roslibpy.Service(provider, "/test/add_two_ints", "rospy_tutorials/AddTwoInts")
    service.advertise(handler)
    # Ops of one connection are handled in order: once this answers, the service is up.
    assert "/test/add_two_ints" in provider.get_services()
    assert call(caller, "/test/add_two_ints", {"a": 2, "b": 40}) == {"sum": 42}
    service.unadvertise()


def test_publish_and_receive(
    seeded_server: RunningServer, ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    talker, listener = ros(seeded_server), ros(seeded_server)
    heard: list[str] = []
    done = threading.Event()

    def on_message(message: dict[str, Any]) -> None:
        heard.append(message["data"])
        if len(heard) == 3:
            done.set()

    sub = roslibpy.Topic(listener, "/chatter", "std_msgs/String")
    sub.subscribe(on_message)
    call(listener, "/anchoring/stats", {})  # the subscribe op has been processed
    pub = roslibpy.Topic(talker, "/chatter", "std_msgs/String")
    pub.advertise()
    for word in ("one", "two", "three"):
        pub.publish(roslibpy.Message({"data": word}))
    assert done.wait(10)
    assert heard == ["one", "two", "three"]


def test_rest_anchors(seeded_server: RunningServer) -> None:
    base = seeded_server.http
    page = httpx.get(f"{base}/anchors", params={"class": "banana", "limit": 3}, timeout=10).json()
    assert page["limit"] == 3
    assert len(page["anchors"]) == 3
    assert page["total"] > 3
    one = httpx.get(f"{base}/anchors/{page['anchors'][0]['symbol']}", timeout=10).json()
    assert one["class"] == "banana"
    assert "history" in one
    assert httpx.get(f"{base}/anchors/banana-99999", timeout=10).status_code == 404
    assert httpx.delete(f"{base}/anchors/banana-99999", timeout=10).status_code == 404
    assert httpx.get(f"{base}/health", timeout=10).json()["database"] == "ok"
    assert "anchor_server_anchors 6830.0" in httpx.get(f"{base}/metrics", timeout=10).text
    spec = httpx.get(f"{base}/openapi.json", timeout=10).json()
    assert {"/anchors", "/anchors/{symbol}", "/health", "/metrics"} <= spec["paths"].keys()


@pytest.mark.parametrize(
    ("body", "status", "detail"),
    [
        ({"class": "unicornfood", "color": "red", "size": "small"}, 422, "synset"),
        ({"class": "milk"}, 422, "size or extent"),
        ({"class": "milk", "size": "small"}, 422, "color"),
        ({"class": "milk", "size": "gigantic", "color": "red"}, 422, ""),
        ({"class": "milk", "size": "small", "color": "red", "colour": "red"}, 422, ""),
        ({"class": "milk", "size": "small", "color": "red", "color_histogram": [0.5]}, 422, "256"),
        ({"class": "milk", "size": "small", "color": "red", "symbol": "milk-1"}, 409, "exists"),
    ],
)  # fmt: skip
def test_rest_create_validation(
    seeded_server: RunningServer, body: dict[str, Any], status: int, detail: str
) -> None:
    response = httpx.post(f"{seeded_server.http}/anchors", json=body, timeout=10)
    assert response.status_code == status, response.text
    assert detail in response.text


def test_rest_create_derives_size_and_colour(start_server: Callable[..., RunningServer]) -> None:
    server = start_server(ANCHOR_SEED_ANCHORS="400")
    red = [0.0] * 256
    red[0 * 16 + 3 * 4 + 3] = 1.0  # hue bin 0, saturation and value bins 3: pure red
    body = {"class": "apple", "extent": {"x": 2.0, "y": 2.0, "z": 2.0}, "color_histogram": red}
    created = httpx.post(f"{server.http}/anchors", json=body, timeout=30).json()
    assert created["synset"] == "apple.n.01"
    assert created["size"] == "huge"
    assert created["color"] == "red"
    assert created["symbol"].startswith("apple-")


def create_cup(server: RunningServer, x: float) -> str:
    """Create a small blue cup at ``(x, 0, 0.8)`` over REST; return its symbol."""
    body = {
        "class": "cup",
        "color": "blue",
        "size": "small",
        "position": {"x": x, "y": 0, "z": 0.8},
    }
    created = httpx.post(f"{server.http}/anchors", json=body, timeout=30)
    assert created.status_code == 201, created.text
    symbol: str = created.json()["symbol"]
    return symbol


def test_merge_makes_the_absorbed_symbols_aliases(
    start_server: Callable[..., RunningServer], ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    server = start_server(ANCHOR_SEED_ANCHORS="0")
    client = ros(server)
    merged = threading.Event()
    topic = roslibpy.Topic(client, "/anchoring/anchors", "anchoring_msgs/AnchorChange")
    topic.subscribe(lambda m: merged.set() if m["kind"] == "merged" else None)
    call(client, "/anchoring/stats", {})  # the subscription is in place
    keep, twin, other = (create_cup(server, x) for x in (0.1, 0.5, 0.9))

    reply = call(client, "/anchoring/merge", {"keep": keep, "absorbed": [twin, twin]})
    assert reply["anchor"]["symbol"] == keep
    assert reply["anchor"]["merged"] == [twin]
    assert merged.wait(10)
    # The old symbol resolves to the keeper; the keeper kept its own position.
    got = call(client, "/anchoring/get", {"symbol": twin})["anchor"]
    assert (got["symbol"], got["position"]["x"]) == (keep, 0.1)
    assert call(client, "/anchoring/stats", {})["anchors"] == 2

    over_rest = httpx.post(f"{server.http}/anchors/{other}/merge", json={"absorbed": [keep]})
    assert over_rest.status_code == 200, over_rest.text
    assert set(over_rest.json()["merged"]) == {keep, twin}
    assert httpx.get(f"{server.http}/anchors/{twin}", timeout=10).json()["symbol"] == other


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ({"keep": "cup-1"}, "'absorbed' must be a list"),
        ({"keep": "cup-1", "absorbed": []}, "'absorbed' must be a list"),
        ({"keep": "cup-1", "absorbed": "cup-2"}, "'absorbed' must be a list"),
        ({"keep": "cup-1", "absorbed": [7]}, "'absorbed' must be a list"),
        ({"absorbed": ["cup-2"]}, "'keep' is required"),
        ({"keep": "cup-1", "absorbed": ["cup-404"]}, "no anchor with symbol 'cup-404'"),
        ({"keep": "cup-404", "absorbed": ["cup-1"]}, "no anchor with symbol 'cup-404'"),
        ({"keep": "cup-1", "absorbed": ["cup-1"]}, "cannot merge 'cup-1' into itself"),
        ({"keep": "cup-1", "absorbed": ["cup-2"], "force": True}, "unknown argument"),
    ],
)
def test_merge_refuses_bad_calls_with_a_reason(
    merge_server: RunningServer,
    ros: Callable[[RunningServer], roslibpy.Ros],
    args: dict[str, Any],
    message: str,
) -> None:
    with pytest.raises(Exception, match=message):
        call(ros(merge_server), "/anchoring/merge", args)
    assert call(ros(merge_server), "/anchoring/stats", {})["anchors"] == 2  # nothing merged


@pytest.fixture(scope="module")
def merge_server(mongo_uri: str) -> Iterator[RunningServer]:
    """A server with two cups, cup-1 and cup-2."""
    server = launch_server(mongo_uri, f"t_merge_{uuid.uuid4().hex[:8]}", ANCHOR_SEED_ANCHORS="0")
    try:
        for x in (0.1, 0.5):
            create_cup(server, x)
        yield server
    finally:  # also when a cup could not be made: never leave a server behind
        server.stop()

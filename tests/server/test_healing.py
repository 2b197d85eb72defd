"""Healing over the wire: percepts published to ``/anchoring/percepts`` of a running server,
an object that returns half in view and is then seen whole; a real roslibpy client reads
the heal from ``/anchoring/perception/frames`` and ``/anchoring/anchors``."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import roslibpy

from anchoring.perception.messages import MESSAGE_TYPE, TOPIC, encode_message
from tests.anchoring.management.conftest import make_percept
from tests.conftest import RunningServer
from tests.server.feed import Feed, call

T0 = 1_700_000_000.0
HERE, THERE = (0.0, 0.0, 0.8), (0.6, 0.0, 0.8)


def test_a_young_anchor_is_healed_into_the_old_one_and_said_so(
    start_server: Callable[..., RunningServer], ros: Callable[[RunningServer], Any]
) -> None:
    client = ros(start_server(ANCHOR_SEED_ANCHORS="0"))
    feed = Feed(client)
    sliver = make_percept(
        position=THERE, extent=(0.02, 0.02, 0.03), top=(("cup", 0.5), ("coffee_mug", 0.2))
    )
    frames = [
        *((T0 + dt, make_percept(position=HERE)) for dt in (0.0, 0.5, 1.0)),
        (T0 + 5.0, sliver),
        (T0 + 5.5, make_percept(position=THERE)),
    ]
    topic = roslibpy.Topic(client, TOPIC, MESSAGE_TYPE)
    for t, p in frames:
        topic.publish(roslibpy.Message(encode_message([p], stamp=t, frame_id="map")))

    def healed(messages: list[dict[str, Any]]) -> bool:
        return any(m["anchor"] is None and m.get("merged_into") for m in messages)

    feed.wait_for(healed)
    (delete,) = [m for m in feed.messages if m["anchor"] is None]
    assert (delete["symbol"], delete["merged_into"]) == ("cup-1", "coffee_mug-1")

    done = call(client, "/anchoring/perception/frames", {"after": T0 + 5.2})
    (outcome,) = done["frames"][0]["outcomes"]
    assert outcome == {
        "percept": 0, "symbol": "coffee_mug-1", "action": "reacquired", "alternatives": [],
        "absorbed": "cup-1",
    }  # fmt: skip
    anchors = call(client, "/anchoring/find", {"class": "coffee_mug"})
    assert [a["symbol"] for a in anchors["anchors"]] == ["coffee_mug-1"]

"""``/anchoring/where`` on the running server: a ball under a cup, asked over rosbridge.

Frames of a short shell game (a cup is put over the ball, two swaps, then that cup is
lifted) are rendered, perceived by the real pipeline and published by a real roslibpy
client on ``/anchoring/percepts``; the server anchors them with the tracker plugged in. The
ball's anchor must then be *tracked* under the anchor of the cup that holds it (as
``/anchoring/where``, ``/anchoring/get`` and the ``/anchoring/anchors`` topic say), and
*observed* again, with the same symbol, once the cup is lifted. The dialogue bridge, asked
where the ball is while it is hidden, names that cup.

The server is exactly ``anchor-server run``: the tracker is one of its default plugins.
"""

from __future__ import annotations

import asyncio
import math
import uuid
from collections.abc import Callable, Iterator
from typing import Any

import pytest
import roslibpy

from anchoring.perception.messages import MESSAGE_TYPE, TOPIC, encode_message
from anchoring.sim.scenarios import ScenarioFrame, run_scenario
from anchoring.sim.scenarios.unobserved import TrackingScenario, shell_game
from dialogue_bridge.client import RosbridgeClient
from dialogue_bridge.dialogue import DialogueBridge, TurnResult
from dialogue_bridge.understanding import Understander
from tests.conftest import RunningServer, launch_server
from tests.server.feed import Feed, call

pytestmark = pytest.mark.slow


def _scenario() -> TrackingScenario:
    """The first seed whose lifted cup is the ball's and that has no distractors."""
    for seed in range(100):
        sc = shell_game(seed, swaps=2)
        if sc.role("lifted") == sc.role("ball_cup") and len(sc.sequence.tracks) == 4:
            return sc
    raise AssertionError("no such shell game among 100 seeds")


@pytest.fixture(scope="module")
def game() -> tuple[TrackingScenario, list[ScenarioFrame]]:
    sc = _scenario()
    return sc, list(run_scenario(sc, seed=sc.seed))


@pytest.fixture
def server(mongo_uri: str) -> Iterator[RunningServer]:
    running = launch_server(mongo_uri, f"t_where_{uuid.uuid4().hex[:10]}", ANCHOR_SEED_ANCHORS="0")
    yield running
    running.stop()


async def ask(server: RunningServer, utterance: str) -> TurnResult:
    """One turn of the dialogue bridge, over its own WebSocket connection."""
    async with RosbridgeClient(server.ws, timeout=30) as client:
        bridge = DialogueBridge(client, Understander(), timeout=30)
        await bridge.refresh_vocabulary()
        return await bridge.handle(utterance)


def publish(client: roslibpy.Ros, frames: list[ScenarioFrame]) -> None:
    topic = roslibpy.Topic(client, TOPIC, MESSAGE_TYPE)
    for f in frames:
        topic.publish(roslibpy.Message(encode_message(f.percepts, stamp=f.t, frame_id="map")))


def processed(t: float) -> Callable[[list[dict[str, Any]]], bool]:
    """Some anchor was seen in the frame stamped ``t`` (the frame has been anchored)."""
    return lambda messages: any(
        m["anchor"] and abs(m["anchor"]["last_seen"] - t) < 1e-3 for m in messages
    )


def last_percept(frames: list[ScenarioFrame], oid: int) -> tuple[float, tuple[float, float, float]]:
    """When and where object ``oid`` was last perceived."""
    for f in reversed(frames):
        for p, label in zip(f.percepts, f.labels, strict=True):
            if label == oid:
                return f.t, p.position
    raise AssertionError(f"object {oid} was never perceived")


def anchor_of(feed: Feed, frames: list[ScenarioFrame], oid: int) -> str:
    """The anchor that object ``oid``'s last percept re-acquired or acquired: the change
    of that frame that put an anchor exactly at the percept's position."""
    t, position = last_percept(frames, oid)
    found = {
        m["symbol"]
        for m in feed.messages
        if m["anchor"]
        and abs(m["anchor"]["last_seen"] - t) < 1e-3
        and math.dist(position, tuple(m["anchor"]["position"][k] for k in "xyz")) < 1e-3
    }
    assert len(found) == 1, (oid, found)
    return found.pop()


def test_the_ball_under_a_cup_is_tracked_with_it_and_found_again_when_revealed(
    game: tuple[TrackingScenario, list[ScenarioFrame]],
    server: RunningServer,
    ros: Callable[[RunningServer], roslibpy.Ros],
) -> None:
    sc, frames = game
    start = frames[0].t
    before = [f for f in frames if f.t - start <= sc.marks["eval"]]
    after = [f for f in frames if f.t - start > sc.marks["eval"]]
    client = ros(server)
    feed = Feed(client)
    publish(client, before)
    feed.wait_for(processed(before[-1].t))

    found = call(client, "/anchoring/find", {"limit": 100}, timeout=20)["anchors"]
    ball = anchor_of(feed, before, sc.role("ball"))
    cup = anchor_of(feed, before, sc.role("ball_cup"))
    where = call(client, "/anchoring/where", {"symbol": ball}, timeout=20)
    assert where["state"] == "tracked"
    best = where["hypotheses"][0]
    assert best["of"] == cup
    assert best["relation"] in ("under", "in")
    assert best["p"] > 0.5
    assert best["carried"] is True  # the cup moved with it
    assert best["of_state"] == "observed"
    assert sum(h["p"] for h in where["hypotheses"]) == pytest.approx(1.0, abs=1e-3)
    cup_now = next(a for a in found if a["symbol"] == cup)["position"]
    assert (
        math.dist((where["position"]["x"], where["position"]["y"]), (cup_now["x"], cup_now["y"]))
        < 0.06
    )
    detail = call(client, "/anchoring/get", {"symbol": ball, "history_limit": 200}, timeout=20)[
        "anchor"
    ]
    assert detail["state"] == "tracked"
    assert detail["tracking"]["hypotheses"][0]["of"] == cup
    assert detail["extra"] == {}  # anchoring's state is not the user's free-form data
    assert "tracked" in {h["state"] for h in detail["history"]}
    tracked = [
        m["anchor"]
        for m in feed.messages
        if m["symbol"] == ball and m["anchor"] and m["anchor"]["state"] == "tracked"
    ]
    assert tracked, "the feed never said the ball was tracked"
    assert tracked[-1]["tracking"]["hypotheses"][0]["of"] == cup
    assert 0.0 < tracked[-1]["tracking"]["confidence"] <= 1.0
    listed = next(a for a in found if a["symbol"] == ball)
    assert listed["tracking"]["hypotheses"][0] == {
        "relation": best["relation"],
        "of": cup,
        "p": pytest.approx(best["p"], abs=1e-6),
    }
    assert next(a for a in found if a["symbol"] == cup)["tracking"] is None  # observed
    # The ball's symbol keeps the class of its first sighting; its class is the latest one.
    answer = asyncio.run(ask(server, f"where is the {detail['class'].replace('_', ' ')}"))
    assert answer.symbols == (ball,), answer
    assert f"I cannot see {ball} right now" in answer.text
    assert f"{best['relation']} {cup}" in answer.text, answer.text
    # ... and as "the ball" (a word for a kind of thing, answered by the semantic layer)
    assert detail["class"] == "tennis_ball"
    assert asyncio.run(ask(server, "where is the ball?")).text == answer.text
    # ... and by its symbol, even when the symbol's class word is no category any more
    by_symbol = asyncio.run(ask(server, f"where is {ball.replace('_', ' ').replace('-', ' ')}"))
    assert by_symbol.text == answer.text
    status = call(client, "/anchoring/tracking/status", {}, timeout=20)
    assert status["frames"] == len(before)
    assert status["beliefs"] >= 1

    # the cup is lifted: the ball is perceived again, under its old symbol
    publish(client, after)
    feed.wait_for(processed(after[-1].t))
    where = call(client, "/anchoring/where", {"symbol": ball}, timeout=20)
    assert where["state"] == "observed"
    assert [h["relation"] for h in where["hypotheses"]] == ["seen"]
    assert anchor_of(feed, after, sc.role("ball")) == ball
    again = call(client, "/anchoring/get", {"symbol": ball}, timeout=20)["anchor"]
    assert again["tracking"] is None
    assert again["extra"] == {}


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ({}, "'symbol' is required"),
        ({"symbol": "nothing-7"}, "no anchor with symbol 'nothing-7'"),
        ({"symbol": "cup-1", "near": "me"}, "unknown argument"),
        ({"symbol": 12}, "'symbol' must be a string"),
    ],
)
def test_where_refuses_bad_calls_with_a_reason(
    server: RunningServer,
    ros: Callable[[RunningServer], roslibpy.Ros],
    args: dict[str, Any],
    message: str,
) -> None:
    client = ros(server)
    with pytest.raises(Exception, match=message):
        call(client, "/anchoring/where", args, timeout=20)

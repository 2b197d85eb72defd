"""The semantic services on the running server, called by roslibpy and over REST."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import httpx
import pytest
import roslibpy

from tests.conftest import RunningServer

FOOD_LIKE = {"food.n.01", "food.n.02", "solid_food.n.01", "foodstuff.n.02", "beverage.n.01"}
NOT_FOOD = {"detergent", "soap", "spoon", "fork", "table_knife", "bleach", "sponge"}


def request(client: roslibpy.Ros, args: dict[str, Any]) -> dict[str, Any]:
    service = roslibpy.Service(client, "/semantic/request", "semantic_msgs/Request")
    result: dict[str, Any] = service.call(roslibpy.ServiceRequest(args), timeout=30)
    return result


@pytest.mark.parametrize(
    ("args", "answer_types", "must_include"),
    [
        ({"noun": "eatable"}, {"ancestor", "subsumed", "similar"}, None),
        ({"verb": "drink"}, {"ancestor", "subsumed"}, None),
        ({"noun": "beverage"}, {"ancestor", "subsumed"}, None),
        ({"noun": "fruit"}, {"ancestor", "subsumed"}, None),
        ({"noun": "food"}, {"ancestor", "subsumed"}, None),
        ({"noun": "solid_food"}, {"ancestor", "subsumed"}, None),
        ({"noun": "milk"}, {"exact"}, "milk"),
        ({"noun": "apples"}, {"exact"}, "apple"),
        ({"noun": "coffee mug"}, {"exact"}, "coffee_mug"),
    ],
)
def test_table_6_1_and_exact_requests(
    seeded_server: RunningServer,
    ros: Callable[[RunningServer], roslibpy.Ros],
    args: dict[str, Any],
    answer_types: set[str],
    must_include: str | None,
) -> None:
    answer = request(ros(seeded_server), {**args, "limit": 10})
    assert answer["answer_type"] in answer_types, answer["reason"]
    categories = {c["category"] for c in answer["candidates"]}
    assert categories, answer
    assert not categories & NOT_FOOD
    assert answer["sentence"]
    if must_include is not None:
        assert categories == {must_include}
    for candidate in answer["candidates"]:
        assert {
            "symbol",
            "category",
            "synset",
            "score",
            "color",
            "size",
            "location",
        } <= candidate.keys()


def test_something_to_eat_offers_food(
    seeded_server: RunningServer, ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    answer = request(ros(seeded_server), {"noun": "eatable", "limit": 50})
    assert answer["ancestor"]["synset"] in FOOD_LIKE


@pytest.mark.parametrize(
    "args",
    [
        {"noun": ""},
        {"noun": "x" * 100_000},
        {"noun": 42},
        {"noun": ["milk"]},
        {"noun": "Käsekuchenbrötchen"},
        {"noun": "blorptastic"},
        {},
        {"verb": None, "noun": None},
    ],
)
def test_bad_words_are_answered_with_none(
    seeded_server: RunningServer, ros: Callable[[RunningServer], roslibpy.Ros], args: dict[str, Any]
) -> None:
    answer = request(ros(seeded_server), args)
    assert answer["answer_type"] == "none"
    assert answer["reason"]


@pytest.mark.parametrize(
    ("args", "message"),
    [({"noun": "milk", "limit": "ten"}, "limit"), ({"nounn": "milk"}, "unknown argument")],
)
def test_malformed_calls_fail_readably(
    seeded_server: RunningServer,
    ros: Callable[[RunningServer], roslibpy.Ros],
    args: dict[str, Any],
    message: str,
) -> None:
    client = ros(seeded_server)
    with pytest.raises(Exception, match=message):
        request(client, args)
    assert request(client, {"noun": "milk"})["answer_type"] == "exact"


def test_other_services_and_rest(
    seeded_server: RunningServer, ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    client = ros(seeded_server)

    def call(name: str, args: dict[str, Any]) -> dict[str, Any]:
        result: dict[str, Any] = roslibpy.Service(client, name, "any").call(
            roslibpy.ServiceRequest(args), timeout=30
        )
        return result

    similarity = call("/semantic/similarity", {"a": "milk", "b": "beer"})
    assert 0.0 < similarity["score"] <= 1.0
    assert (
        call("/semantic/ancestor", {"words": ["milk", "beer", "coffee"]})["ancestor"]["synset"]
        == "beverage.n.01"
    )
    spoon = call("/semantic/affordances", {"word": "stir"})
    assert "spoon" in {o["category"] for o in spoon["objects"]}
    base = seeded_server.http
    rest = httpx.get(f"{base}/semantic/request", params={"noun": "fruit"}, timeout=30).json()
    assert rest["answer_type"] in {"ancestor", "subsumed"}
    assert (
        httpx.get(
            f"{base}/semantic/request", params={"noun": "milk", "limit": "x"}, timeout=30
        ).status_code
        == 422
    )
    categories = call("/anchoring/categories", {})["categories"]
    cola = next(c for c in categories if c["category"] == "cola")
    assert "cola" in cola["lemmas"]
    assert len(cola["lemmas"]) > 1  # WordNet's other names, for the dialogue grammars
    ranks = dict(zip(cola["lemmas"], cola["lemma_ranks"], strict=True))
    assert ranks["cola"] == 2  # cola.n.01 is the tree; the drink is the second sense
    muffin = next(c for c in categories if c["category"] == "muffin")
    ranks = dict(zip(muffin["lemmas"], muffin["lemma_ranks"], strict=True))
    assert ranks["muffin"] == 1
    assert ranks["gem"] == 4  # "gem" means a muffin only in a rare sense


def test_the_server_is_healthy_only_with_the_semantic_layer_ready(
    start_server: Callable[..., RunningServer], ros: Callable[[RunningServer], roslibpy.Ros]
) -> None:
    # The first thing asked once uvicorn serves: the lexicon is loaded by then.
    server = start_server(ANCHOR_SEED_ANCHORS="200")
    health = httpx.get(f"{server.http}/health", timeout=10)
    assert health.status_code == 200
    assert health.json()["semantic"] == "ready"
    assert "semantic layer ready" in server.log_text()
    # A word no one asked before is answered like any other.
    answer = request(ros(server), {"noun": "gazpacho", "limit": 3})
    assert answer["answer_type"] in {"ancestor", "subsumed", "similar", "exact"}
    assert answer["candidates"]

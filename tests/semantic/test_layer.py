"""The semantic layer over a real anchor store (the session's MongoDB wire-protocol server)."""

from __future__ import annotations

import asyncio
import time
from pathlib import Path

import pytest

from anchoring.model import Anchor
from anchoring.sim.grocery import generate_anchors
from anchoring.store.index import AnchorQuery
from semantic.errors import InvalidRequest, WordNetUnavailableError
from semantic.layer import SemanticConfig, SemanticState
from semantic.lexicon import Lexicon
from semantic.ranking import AnswerType
from semantic.text import WordForm, clean_word
from semantic.wordnet import WordNet
from tests.semantic.conftest import CommandCounter
from tests.semantic.helpers import open_layer, symbols_of, wordnet_sample

pytestmark = pytest.mark.anyio

WIRE_KEYS = {"answer_type", "ancestor", "candidates", "sentence", "reason", "senses"}
CANDIDATE_KEYS = {"symbol", "category", "synset", "score", "color", "size", "location", "room"}

# Table 6.1 of the seed: the key nouns of its sentences.
TABLE_6_1 = [
    ("eatable", AnswerType.ANCESTOR, "food"),
    ("drink", AnswerType.ANCESTOR, "beverage"),
    ("beverage", AnswerType.ANCESTOR, "beverage"),
    ("fruit", AnswerType.ANCESTOR, "fruit"),
    ("food", AnswerType.ANCESTOR, "food"),
    ("solid_food", AnswerType.ANCESTOR, "food"),
]


@pytest.mark.parametrize(("noun", "answer_type", "ancestor_lemma"), TABLE_6_1)
async def test_table_6_1_requests(
    *,
    mongo_uri: str,
    database_name: str,
    wordnet: WordNet,
    small_space: list[Anchor],
    noun: str,
    answer_type: AnswerType,
    ancestor_lemma: str,
) -> None:
    async with open_layer(mongo_uri, database_name, small_space, wordnet=wordnet) as (
        store,
        layer,
    ):
        answer = await layer.request(noun=noun, limit=5)
        wire = answer.to_wire()
        assert wire.keys() >= WIRE_KEYS
        assert wire["answer_type"] == answer_type.value
        assert ancestor_lemma in wire["ancestor"]["lemma"]
        assert 1 <= len(wire["candidates"]) <= 5
        for candidate in wire["candidates"]:
            assert candidate.keys() >= CANDIDATE_KEYS
            anchor = store.index.get(candidate["symbol"])
            assert anchor is not None
            assert anchor.location == candidate["location"]
        assert ancestor_lemma in wire["sentence"]
        categories = {c["category"] for c in wire["candidates"]}
        assert not categories & {"detergent", "spoon", "soap", "fork"}


async def test_a_second_request_touches_no_wordnet_file_and_no_database(
    mongo_uri: str,
    database_name: str,
    small_space: list[Anchor],
    mongo_commands: CommandCounter,
) -> None:
    wordnet = WordNet()
    async with open_layer(mongo_uri, database_name, small_space, wordnet=wordnet) as (_, layer):
        for noun, verb in [("eatable", None), (None, "drink"), ("fruit", "cut")]:
            first = await layer.request(noun=noun, verb=verb)
            calls, reads = wordnet.calls, wordnet.file_reads
            with mongo_commands.counting() as commands:
                again = await layer.request(noun=noun, verb=verb)
            assert (wordnet.calls, wordnet.file_reads) == (calls, reads)
            assert commands == []
            assert again.answer_type is first.answer_type
            assert symbols_of(again) == symbols_of(first)


async def test_first_requests_read_no_nltk_and_cost_nothing_per_category_or_anchor(
    mongo_uri: str, database_name: str, lexicon: Lexicon
) -> None:
    """Counters over first requests for never-heard words, on a space of 16 categories
    and one of all 128 (with ten times the anchors): NLTK is never called, and the work
    a request does is the same in both."""
    space = generate_anchors(5000, seed=9)
    few = set(sorted({a.category for a in space})[:16])
    small = [a for a in space if a.category in few]
    words = [("n", w) for w in wordnet_sample(lexicon, "n", 40, seed=31)]
    words += [("v", w) for w in wordnet_sample(lexicon, "v", 15, seed=31)]
    cleaned = [(pos, clean_word(w, field="noun")) for pos, w in words]
    searched = len({(pos, c.key) for pos, c in cleaned if isinstance(c, WordForm)})
    costs = []
    for i, anchors in enumerate((small, space)):
        wordnet = WordNet()  # never loaded: any NLTK use would load it
        async with open_layer(mongo_uri, f"{database_name}_{i}", anchors, wordnet=wordnet) as (
            _,
            layer,
        ):
            await layer.warm()
            before = layer.counters()
            for pos, word in words:
                await layer.request(**{("noun" if pos == "n" else "verb"): word}, limit=5)
            cost = layer.counters().minus(before)
            categories = len(layer.view.present().refs)
        assert cost.nltk_calls == cost.nltk_file_reads == 0
        assert not wordnet.loaded
        assert cost.lexicon_searches == searched  # one Search per word, nothing more
        assert cost.anchors_scanned == 0
        assert cost.closure_builds == 0
        costs.append((categories, cost))
    (few_categories, few_cost), (all_categories, all_cost) = costs
    assert few_categories == len(few) == 16
    assert all_categories == len({a.category for a in space}) >= 120
    # The same word lookups with 8x the categories, and a few vectorised queries per
    # word (one per query synset), each covering every category: far fewer than there
    # are categories.
    assert few_cost.lexicon_lookups == all_cost.lexicon_lookups
    for cost in (few_cost, all_cost):
        assert 0 < cost.closure_queries < len(words) * 64
    assert all_cost.closure_queries < len(words) * all_categories / 4


@pytest.mark.slow
async def test_answers_equal_those_of_the_nltk_path(
    mongo_uri: str, database_name: str, warm_wordnet: WordNet, lexicon: Lexicon,
    small_space: list[Anchor],
) -> None:  # fmt: skip
    """The layer on the lexicon answers as the layer that searches NLTK for each new word
    (the path before issue 12), over words drawn from all of WordNet and several limits."""
    nouns = wordnet_sample(lexicon, "n", 150, seed=41)
    verbs = wordnet_sample(lexicon, "v", 60, seed=41)
    calls = [{"noun": n} for n in nouns] + [{"verb": v} for v in verbs]
    calls += [{"noun": n, "verb": v} for n, v in zip(nouns[:40], verbs[:40], strict=True)]
    calls += [{"noun": w} for w in ("eatable", "food", "drink", "wine", "juice", "dairy")]
    answers = []
    for i, use_lexicon in enumerate((True, False)):
        config = SemanticConfig(lexicon=use_lexicon, maintain_hypernyms=False)
        async with open_layer(
            mongo_uri, f"{database_name}_{i}", small_space, wordnet=warm_wordnet, config=config
        ) as (_, layer):
            answers.append(
                [
                    (await layer.request(**args, limit=(1, 3, 10, 40)[k % 4])).to_wire()
                    for k, args in enumerate(calls)
                ]
            )
            assert layer.ontology is not None
            assert (layer.ontology.searches > 0) is not use_lexicon
    for args, new, old in zip(calls, answers[0], answers[1], strict=True):
        assert new == old, args


async def test_without_a_corpus_the_layer_says_it_is_degraded(
    mongo_uri: str, database_name: str, tmp_path: Path, small_space: list[Anchor]
) -> None:
    config = SemanticConfig(lexicon_dir=tmp_path / "lexicon", preload_wordnet=False)
    empty = WordNet(str(tmp_path))  # a folder without WordNet in it
    async with open_layer(
        mongo_uri, database_name, wordnet=empty, config=config, annotate=False
    ) as (_, layer):
        assert layer.state is SemanticState.DEGRADED
        assert layer.lexicon is None
        with pytest.raises(WordNetUnavailableError):
            await layer.request(noun="gazpacho")


async def test_after_a_restart_the_stored_ontology_answers_without_wordnet(
    mongo_uri: str, database_name: str, wordnet: WordNet, small_space: list[Anchor]
) -> None:
    async with open_layer(mongo_uri, database_name, small_space, wordnet=wordnet) as (_, layer):
        before = await layer.request(noun="eatable")
        drink_before = await layer.request(verb="drink")
        await layer.flush()
    fresh = WordNet()  # never loaded: any use would load it
    config = SemanticConfig(preload_wordnet=False)
    async with open_layer(mongo_uri, database_name, wordnet=fresh, config=config) as (_, layer):
        after = await layer.request(noun="eatable")
        drink_after = await layer.request(verb="drink")
        assert layer.ontology is not None
        assert layer.ontology.searches == 0
    assert not fresh.loaded
    assert fresh.calls == 0
    assert after.answer_type is before.answer_type
    assert after.ancestor == before.ancestor
    assert drink_after.ancestor == drink_before.ancestor


@pytest.mark.parametrize("lexicon", [True, False], ids=["lexicon", "nltk"])
async def test_concurrent_first_requests_share_one_search(
    *,
    mongo_uri: str,
    database_name: str,
    wordnet: WordNet,
    small_space: list[Anchor],
    lexicon: bool,
) -> None:
    config = SemanticConfig(lexicon=lexicon)
    async with open_layer(
        mongo_uri, database_name, small_space, wordnet=wordnet, config=config
    ) as (_, layer):
        answers = await asyncio.gather(*(layer.request(noun="beverage") for _ in range(20)))
        assert layer.ontology is not None
        searches = (layer.ontology.lexicon_searches, layer.ontology.searches)
        assert searches == ((1, 0) if lexicon else (0, 1))
        assert len({a.ancestor for a in answers}) == 1


def _anchor(symbol: str, category: str, synset: str) -> Anchor:
    now = time.time()
    return Anchor(
        symbol=symbol,
        category=category,
        synset=synset,
        color="white",
        size="medium",
        created=now,
        last_seen=now,
        position=(1.0, 1.0, 0.9),
        location="counter",
        room="kitchen",
    )


async def test_find_adds_new_categories_and_keeps_hypernyms_current(
    mongo_uri: str, database_name: str, wordnet: WordNet, small_space: list[Anchor]
) -> None:
    async with open_layer(mongo_uri, database_name, small_space, wordnet=wordnet) as (
        store,
        layer,
    ):
        before = await layer.request(noun="vessel", limit=100)
        assert "pitcher" not in {c.category for c in before.categories}
        symbol = await store.allocate_symbol("pitcher")
        await store.create(_anchor(symbol, "pitcher", "pitcher.n.02"))
        await layer.flush()
        anchor = store.index.get(symbol)
        assert anchor is not None
        assert "vessel.n.03" in anchor.hypernyms
        assert "container.n.01" in anchor.hypernyms
        assert symbol in store.index.symbols(AnchorQuery(hypernym="vessel.n.03"))
        stored = await store.fetch(symbol)
        assert stored.hypernyms == anchor.hypernyms
        after = await layer.request(noun="vessel", limit=100)
        assert "pitcher" in {c.category for c in after.categories}
        pour = await layer.request(verb="pour")
        assert symbol in symbols_of(pour)


async def test_seeded_anchors_are_annotated_with_their_hypernyms(
    mongo_uri: str, database_name: str, wordnet: WordNet, small_space: list[Anchor]
) -> None:
    async with open_layer(mongo_uri, database_name, small_space[:50], wordnet=wordnet) as (
        store,
        layer,
    ):
        for anchor in store.index:
            assert anchor.hypernyms == layer.hypernyms_of(anchor.synset)
            assert "entity.n.01" in anchor.hypernyms


BAD = [
    ({"noun": 42}, "must be a string"),
    ({"noun": ""}, "empty"),
    ({"noun": "   "}, "empty"),
    ({"noun": "food " * 40}, "too long"),
    ({"noun": "молоко"}, "not English"),
    ({"noun": "mjölk"}, "unknown word"),
    ({"noun": "xyzzy"}, "unknown word"),
    ({"verb": ["eat"]}, "must be a string"),
    ({"verb": "blorpify"}, "unknown verb"),
    ({}, "give a noun or a verb"),
    ({"noun": {"$gt": ""}}, "must be a string"),
]


@pytest.mark.parametrize(("args", "reason"), BAD)
async def test_bad_input_answers_none_with_a_reason(
    *,
    mongo_uri: str,
    database_name: str,
    wordnet: WordNet,
    small_space: list[Anchor],
    args: dict[str, object],
    reason: str,
) -> None:
    async with open_layer(mongo_uri, database_name, small_space[:20], wordnet=wordnet) as (
        _,
        layer,
    ):
        answer = await layer.request(**args)
        wire = answer.to_wire()
        assert wire["answer_type"] == "none"
        assert reason in wire["reason"]
        assert wire["candidates"] == []
        assert wire["sentence"]


@pytest.mark.parametrize("limit", ["10", 2.5, True, [1]])
async def test_a_limit_of_the_wrong_type_is_an_invalid_request(
    mongo_uri: str, database_name: str, wordnet: WordNet, limit: object
) -> None:
    async with open_layer(mongo_uri, database_name, wordnet=wordnet) as (_, layer):
        with pytest.raises(InvalidRequest, match="limit must be an integer"):
            await layer.request(noun="food", limit=limit)


@pytest.mark.parametrize(("limit", "count"), [(1, 1), (3, 3), (0, 1), (10_000, 100)])
async def test_limits_are_clamped(
    *,
    mongo_uri: str,
    database_name: str,
    wordnet: WordNet,
    small_space: list[Anchor],
    limit: int,
    count: int,
) -> None:
    async with open_layer(mongo_uri, database_name, small_space, wordnet=wordnet) as (_, layer):
        answer = await layer.request(noun="food", limit=limit)
        assert len(answer.candidates) == count


@pytest.mark.parametrize(
    ("a", "b", "score", "ancestor"),
    [
        ("milk", "beer", 0.2, "beverage"),
        ("spoon", "fork", 1 / 3, "cutlery"),
        ("apple.n.01", "banana.n.02", 1 / 3, "edible fruit"),
        ("eat", "drink", 1 / 3, "consume"),
    ],
)
async def test_similarity(
    *,
    mongo_uri: str, database_name: str, wordnet: WordNet, a: str, b: str, score: float,
    ancestor: str,
) -> None:  # fmt: skip
    async with open_layer(mongo_uri, database_name, wordnet=wordnet) as (_, layer):
        result = (await layer.similarity(a, b)).to_wire()
        assert result["score"] == pytest.approx(score, abs=1e-4)
        assert ancestor in result["ancestor"]["lemma"]


@pytest.mark.parametrize(
    ("a", "b", "reason"),
    [("milk", "xyzzy", "unknown word"), (3, "milk", "must be a string"),
     ("food.n.99", "milk", "not a WordNet 3.0 synset")],
)  # fmt: skip
async def test_similarity_of_bad_words_is_zero_with_a_reason(
    *, mongo_uri: str, database_name: str, wordnet: WordNet, a: object, b: object, reason: str
) -> None:
    async with open_layer(mongo_uri, database_name, wordnet=wordnet) as (_, layer):
        result = (await layer.similarity(a, b)).to_wire()
        assert result["score"] == 0.0
        assert reason in result["reason"]


@pytest.mark.parametrize(
    ("words", "ancestor"),
    [
        (["milk", "coffee", "beer"], "beverage.n.01"),
        (["spoon", "fork", "table_knife"], "cutlery.n.02"),
        (["apple", "banana", "cherry"], "edible_fruit.n.01"),
        (["cheese.n.01", "pasta.n.02"], "food.n.02"),
    ],
)
async def test_ancestor(
    mongo_uri: str, database_name: str, wordnet: WordNet, words: list[str], ancestor: str
) -> None:
    async with open_layer(mongo_uri, database_name, wordnet=wordnet) as (_, layer):
        result = (await layer.ancestor(words)).to_wire()
        assert result["ancestor"]["synset"] == ancestor
        assert len(result["senses"]) == len(words)


async def test_ancestor_input_problems(
    mongo_uri: str, database_name: str, wordnet: WordNet
) -> None:
    async with open_layer(mongo_uri, database_name, wordnet=wordnet) as (_, layer):
        assert "at least one" in (await layer.ancestor([])).reason
        assert "unknown word" in (await layer.ancestor(["milk", "xyzzy"])).reason
        assert "at most" in (await layer.ancestor(["milk"] * 17)).reason
        with pytest.raises(InvalidRequest):
            await layer.ancestor(42)


@pytest.mark.parametrize(
    ("word", "objects", "actions"),
    [
        ("stir", {"spoon"}, set()),
        ("drink", {"milk", "beer"}, set()),
        ("knife", set(), {"cut"}),
        ("spoon", set(), {"stir", "serve"}),
        ("cup", set(), {"drink"}),
    ],
)
async def test_affordances(
    *,
    mongo_uri: str,
    database_name: str,
    wordnet: WordNet,
    small_space: list[Anchor],
    word: str,
    objects: set[str],
    actions: set[str],
) -> None:
    async with open_layer(mongo_uri, database_name, small_space, wordnet=wordnet) as (_, layer):
        result = (await layer.affordances(word)).to_wire()
        assert objects <= {o["category"] for o in result["objects"][:10]}
        assert actions <= {a["verb"] for a in result["actions"][:6]}


@pytest.mark.parametrize(("word", "reason"), [("", "empty"), ("xyzzy", "unknown word")])
async def test_affordances_of_bad_words(
    mongo_uri: str, database_name: str, wordnet: WordNet, word: str, reason: str
) -> None:
    async with open_layer(mongo_uri, database_name, wordnet=wordnet) as (_, layer):
        result = (await layer.affordances(word)).to_wire()
        assert reason in result["reason"]
        assert result["objects"] == []
        assert result["actions"] == []

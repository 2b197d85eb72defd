"""The closure matrix gives the per-category answers, and so the same rankings."""

from __future__ import annotations

import random

import numpy as np
import pytest

from semantic.affordance import LemmaIndex, combine, rank_verb, verb_scores
from semantic.closures import UNCONNECTED, CategoryClosures, ScalarClosures, closest
from semantic.lexicon import Lexicon
from semantic.ontology import Ontology
from semantic.ranking import CategoryRef, RankConfig, Ranking, rank_noun
from semantic.similarity import path_length
from semantic.wordnet import WordNet
from tests.semantic.helpers import wordnet_sample


@pytest.fixture(scope="module")
def ontology(lexicon: Lexicon, grocery: list[CategoryRef]) -> Ontology:
    """A memory ontology on the lexicon holding the grocery categories."""
    import asyncio

    ontology = Ontology(None, WordNet(), lexicon=lexicon)  # a WordNet never loaded
    asyncio.run(ontology.ensure([r.synset for r in grocery]))
    return ontology


def _pair(
    grocery: list[CategoryRef], ontology: Ontology
) -> tuple[CategoryClosures, ScalarClosures]:
    synsets = [r.synset for r in grocery]
    return CategoryClosures(synsets, ontology.records), ScalarClosures(synsets, ontology.records)


def test_path_lengths_equal_the_per_category_ones(
    lexicon: Lexicon, grocery: list[CategoryRef], ontology: Ontology
) -> None:
    matrix, scalar = _pair(grocery, ontology)
    names = random.Random(3).sample(lexicon.data.names, 600)
    for name in [*names, "milk.n.01", "food.n.02", "eat.v.01", "entity.n.01"]:
        sense = lexicon.record(name)
        lengths = matrix.lengths(sense)
        assert np.array_equal(lengths, scalar.lengths(sense)), name
        for ref, length in zip(grocery[:5], lengths, strict=False):
            expected = path_length(sense, ontology.records[ref.synset])
            assert length == (UNCONNECTED if expected is None else expected)
        assert np.array_equal(matrix.depth_below(name), scalar.depth_below(name)), name


def test_categories_without_a_record_are_unconnected(lexicon: Lexicon, ontology: Ontology) -> None:
    synsets = ["milk.n.01", "no_such.n.01", "beer.n.01"]
    for closures in (
        CategoryClosures(synsets, ontology.records),
        ScalarClosures(synsets, ontology.records),
    ):
        assert closures.has_record.tolist() == [True, False, True]
        beverage = lexicon.record("beverage.n.01")
        lengths = closures.lengths(beverage)
        assert lengths[1] == UNCONNECTED
        assert lengths[0] == 1  # milk is a beverage
        assert lengths[2] == path_length(beverage, lexicon.record("beer.n.01")) == 3
        scores, which = closest(closures, [lexicon.record("beverage.n.01")])
        assert which.tolist() == [0, -1, 0]
        assert scores[1] == 0.0


def _rankings(
    word: str,
    pos: str,
    ontology: Ontology,
    grocery: list[CategoryRef],
    closures: CategoryClosures | ScalarClosures,
) -> Ranking:
    import asyncio

    config = RankConfig()
    if pos == "n":
        entry = asyncio.run(ontology.word(word, "n"))
        return rank_noun(entry, grocery, ontology.records, config, closures=closures)
    entry = asyncio.run(ontology.word(word, "v"))
    lemmas = LemmaIndex.build(grocery, ontology.records, config.too_general)
    return rank_verb(
        entry, grocery, ontology.records, lemmas=lemmas, edges=[], config=config,
        closures=closures,
    )  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize(("pos", "count"), [("n", 400), ("v", 150)])
def test_rankings_equal_the_per_category_computation(
    *,
    lexicon: Lexicon,
    grocery: list[CategoryRef],
    ontology: Ontology,
    pos: str,
    count: int,
) -> None:
    matrix, scalar = _pair(grocery, ontology)
    table = ["eatable", "food", "drink", "fruit", "dairy", "wine"] if pos == "n" else ["eat"]
    for word in [*table, *wordnet_sample(lexicon, pos, count, seed=21)]:
        new = _rankings(word, pos, ontology, grocery, matrix)
        old = _rankings(word, pos, ontology, grocery, scalar)
        assert new == old, word


def test_noun_and_verb_together_equal_the_per_category_computation(
    lexicon: Lexicon, grocery: list[CategoryRef], ontology: Ontology
) -> None:
    import asyncio

    config = RankConfig()
    matrix, scalar = _pair(grocery, ontology)
    lemmas = LemmaIndex.build(grocery, ontology.records, config.too_general)
    nouns = ["fruit", "food", "drink", *wordnet_sample(lexicon, "n", 40, seed=4)]
    verbs = ["cut", "eat", "pour", *wordnet_sample(lexicon, "v", 40, seed=4)]
    for noun, verb in zip(nouns, verbs, strict=True):
        results = []
        for closures in (matrix, scalar):
            n_entry = asyncio.run(ontology.word(noun, "n"))
            v_entry = asyncio.run(ontology.word(verb, "v"))
            records = ontology.records
            verb_ranking = rank_verb(
                v_entry, grocery, records, lemmas=lemmas, edges=[], config=config,
                closures=closures,
            )  # fmt: skip
            scores = verb_scores(
                v_entry, grocery, records, lemmas=lemmas, edges=[], config=config,
                closures=closures,
            )  # fmt: skip
            noun_ranking = rank_noun(n_entry, grocery, records, config, closures=closures)
            results.append(
                combine(
                    noun_ranking,
                    v_entry,
                    verb_ranking,
                    scores=scores,
                    records=records,
                    config=config,
                )
            )
        assert results[0] == results[1], (noun, verb)

"""The compiled lexicon gives what NLTK gives: records, lookups and whole Searches."""

from __future__ import annotations

import random
import shutil
from pathlib import Path

import pytest

from semantic.errors import LexiconError
from semantic.lexicon import Lexicon
from semantic.lexicon_cache import lexicon_path, load_lexicon
from semantic.resolve import SearchLimits, search
from semantic.wordnet import WordNet
from tests.semantic.helpers import wordnet_sample

# Inflections, exceptions, multiword and odd forms that morphy handles (or must not).
FORMS = [
    ("berries", "n"), ("geese", "n"), ("mice", "n"), ("dishes", "n"), ("knives", "n"),
    ("glasses", "n"), ("boxes", "n"), ("women", "n"), ("solid_food", "n"), ("Food", "n"),
    ("cleaning_agent", "n"), ("ate", "v"), ("running", "v"), ("stirred", "v"), ("cut", "v"),
    ("drinks", "v"), ("washes", "v"), ("went", "v"), ("xyzzy", "n"), ("", "n"), ("s", "n"),
]  # fmt: skip


def test_every_sampled_record_equals_nltks(lexicon: Lexicon, wordnet: WordNet) -> None:
    # Compiling compares all 117,659; this re-checks a sample against a separate reader.
    names = random.Random(5).sample(lexicon.data.names, 1500)
    for name in [*names, "milk.n.01", "entity.n.01", "eat.v.01", "good.a.01", "new_york.n.01"]:
        assert lexicon.record(name) == wordnet.record(name), name


@pytest.mark.parametrize(("word", "pos"), FORMS)
def test_lookups_equal_nltks(lexicon: Lexicon, wordnet: WordNet, word: str, pos: str) -> None:
    assert lexicon.senses(word, pos) == wordnet.senses(word, pos)
    assert lexicon.base_forms(word, pos) == wordnet.base_forms(word, pos)
    assert lexicon.is_lemma(word, pos) == wordnet.is_lemma(word, pos)
    token = word.rsplit("_", maxsplit=1)[-1]
    assert lexicon.compounds(token, pos) == wordnet.compounds(token, pos)


@pytest.mark.parametrize("pos", ["n", "v"])
def test_lookups_of_sampled_lemmas_equal_nltks(
    lexicon: Lexicon, warm_wordnet: WordNet, pos: str
) -> None:
    for word in wordnet_sample(lexicon, pos, 400, seed=7):
        for form in (word, word + "s", word + "ed"):
            assert lexicon.senses(form, pos) == warm_wordnet.senses(form, pos), form
            assert lexicon.base_forms(form, pos) == warm_wordnet.base_forms(form, pos), form


@pytest.mark.slow
@pytest.mark.parametrize(("pos", "count"), [("n", 300), ("v", 120)])
def test_a_search_on_the_lexicon_equals_one_on_nltk(
    lexicon: Lexicon, warm_wordnet: WordNet, pos: str, count: int
) -> None:
    limits = SearchLimits()
    for word in wordnet_sample(lexicon, pos, count):
        entry, records = search(lexicon, word, pos, limits)
        nltk_entry, nltk_records = search(warm_wordnet, word, pos, limits)
        assert entry == nltk_entry, word
        assert records == nltk_records, word


@pytest.mark.parametrize(
    ("name", "canonical"),
    [("milk.n.01", "milk.n.01"), ("Food.N.2", "food.n.02"), ("domestic_dog.n.01", "dog.n.01")],
)
def test_synset_names_are_read_as_nltk_reads_them(
    lexicon: Lexicon, wordnet: WordNet, name: str, canonical: str
) -> None:
    assert lexicon.record(name).name == canonical == wordnet.record(name).name
    assert lexicon.exists(name)


@pytest.mark.parametrize("name", ["food.n.99", "xyzzy.n.01", "food", "food.n.x", "food.q.01"])
def test_unknown_synsets_raise_key_error(lexicon: Lexicon, name: str) -> None:
    assert not lexicon.exists(name)
    with pytest.raises(KeyError):
        lexicon.record(name)
    with pytest.raises(KeyError):
        lexicon.hyponym_closure(name, 10)


def test_hyponym_closure_equals_nltks(lexicon: Lexicon, wordnet: WordNet) -> None:
    for name in ["beverage.n.01", "food.n.02", "cut.v.01", "city.n.01"]:
        assert lexicon.hyponym_closure(name, 150) == wordnet.hyponym_closure(name, 150)


def test_the_file_round_trips(lexicon: Lexicon) -> None:
    again = Lexicon.from_bytes(lexicon.to_bytes())
    assert again.key == lexicon.key
    assert len(again) == len(lexicon) == 117659
    for name in ["milk.n.01", "stir.v.01", "entity.n.01"]:
        assert again.record(name) == lexicon.record(name)


@pytest.mark.parametrize(
    ("raw", "message"),
    [
        (b"", "not a lexicon file"),
        (b"[1, 2]", "format"),
        (b'{"format": 99}', "format 99"),
        (b'{"format": 1, "names": []}', "malformed"),
    ],
)
def test_a_bad_file_is_a_lexicon_error(raw: bytes, message: str) -> None:
    with pytest.raises(LexiconError, match=message):
        Lexicon.from_bytes(raw)


def test_a_corrupt_file_is_not_used(lexicon: Lexicon, tmp_path: Path) -> None:
    wordnet = WordNet()
    path = lexicon_path(wordnet, tmp_path)
    with pytest.raises(LexiconError, match="no compiled lexicon"):
        load_lexicon(wordnet, tmp_path, build=False)
    shutil.copyfile(lexicon_path(wordnet), path)
    assert load_lexicon(wordnet, tmp_path, build=False).key == lexicon.key
    path.write_bytes(path.read_bytes()[: 1 << 20])  # truncated
    with pytest.raises(LexiconError, match="no compiled lexicon"):
        load_lexicon(wordnet, tmp_path, build=False)
    assert not wordnet.loaded  # locating the corpus and reading the file need no NLTK

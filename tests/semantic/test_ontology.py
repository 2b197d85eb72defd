"""The ontology collections in MongoDB."""

from __future__ import annotations

import pytest

from anchoring.model import Anchor
from semantic.concepts import SynsetRecord
from semantic.layer import SemanticConfig
from semantic.ontology import ONTOLOGY, WORDS
from semantic.resolve import WordEntry
from semantic.wordnet import WordNet
from tests.semantic.helpers import open_layer

pytestmark = pytest.mark.anyio


@pytest.mark.parametrize("lexicon", [True, False], ids=["lexicon", "nltk"])
async def test_one_document_per_synset_with_every_hypernym_path(
    *,
    mongo_uri: str,
    database_name: str,
    wordnet: WordNet,
    small_space: list[Anchor],
    lexicon: bool,
) -> None:
    config = SemanticConfig(lexicon=lexicon)
    async with open_layer(
        mongo_uri, database_name, small_space[:30], wordnet=wordnet, config=config
    ) as (store, layer):
        await layer.request(noun="beverage")
        await layer.flush()
        db = store.db
        milk = await db[ONTOLOGY].find_one({"_id": "milk.n.01"})
        assert milk is not None
        record = SynsetRecord.from_doc(milk)
        assert record == wordnet.record("milk.n.01")
        assert len(milk["paths"]) == 4  # milk.n.01 has four hypernym paths in WordNet 3.0
        assert "beverage.n.01" in milk["hypernyms"]
        assert "food.n.01" in milk["ancestors"]
        assert milk["depth"] == record.depth
        beverage = await db[ONTOLOGY].find_one({"_id": "beverage.n.01"})
        assert beverage is not None
        assert "milk.n.01" in beverage["hyponyms"]
        # multikey field: every synset below beverage.n.01 that was reached
        below = {d["_id"] async for d in db[ONTOLOGY].find({"ancestors": "beverage.n.01"})}
        if lexicon:
            # What is written is the anchor space's ontology: its categories and ancestors.
            anchored = {a.synset for a in small_space[:30]}
            under = {s for s in anchored if "beverage.n.01" in wordnet.record(s).distances()}
            assert under
            assert below == under | {"beverage.n.01"}
        else:  # a Search's exploration (hyponyms included) is written too
            assert {"milk.n.01", "coffee.n.01", "beer.n.01"} <= below
        indexes = {i["name"] async for i in await db[ONTOLOGY].list_indexes()}
        assert "ancestors" in indexes
        word = await db[WORDS].find_one({"_id": "n:beverage"})
        if lexicon:
            # The lexicon resolves a word faster than MongoDB reads it back: not written.
            assert word is None
        else:
            assert word is not None
            assert WordEntry.from_doc(word).senses == ("beverage.n.01",)


async def test_the_anchor_space_ontology_is_written_once(
    mongo_uri: str, database_name: str, wordnet: WordNet, small_space: list[Anchor]
) -> None:
    async with open_layer(mongo_uri, database_name, small_space[:30], wordnet=wordnet) as (
        store,
        layer,
    ):
        await layer.flush()
        count = await store.db[ONTOLOGY].count_documents({})
        assert count > 0
    # A restart takes the same records from the lexicon and finds them stored.
    async with open_layer(mongo_uri, database_name, wordnet=wordnet) as (store, layer):
        await layer.request(noun="food")
        await layer.flush()
        assert await store.db[ONTOLOGY].count_documents({}) == count


def test_records_round_trip_through_documents(wordnet: WordNet) -> None:
    for name in ["milk.n.01", "spoon.n.01", "eat.v.01", "stir.v.01", "entity.n.01"]:
        record = wordnet.record(name)
        assert SynsetRecord.from_doc(record.to_doc()) == record

"""Helpers of the semantic tests."""

from __future__ import annotations

import contextlib
import random
from collections.abc import AsyncIterator, Sequence
from typing import Any

from anchoring.model import Anchor
from anchoring.store import AnchorStore, StoreConfig
from semantic.layer import SemanticConfig, SemanticLayer
from semantic.lexicon import Lexicon
from semantic.wordnet import WordNet


@contextlib.asynccontextmanager
async def open_layer(
    uri: str,
    database: str,
    anchors: Sequence[Anchor] = (),
    *,
    wordnet: WordNet | None = None,
    config: SemanticConfig | None = None,
    annotate: bool = True,
) -> AsyncIterator[tuple[AnchorStore, SemanticLayer]]:
    """An open store seeded with ``anchors`` and a started layer over it."""
    store = AnchorStore(StoreConfig(uri, database=database, timeout_s=20.0))
    await store.open()
    layer = SemanticLayer(store, config or SemanticConfig(), wordnet=wordnet)
    try:
        await layer.start()
        await layer.wait_ready()
        if anchors:
            seeded = await layer.annotate(anchors) if annotate else list(anchors)
            await store.import_anchors(seeded)
        yield store, layer
    finally:
        await layer.close()
        await store.close()


def symbols_of(answer: Any) -> list[str]:
    return [c.symbol for c in answer.candidates]


def wordnet_sample(lexicon: Lexicon, pos: str, k: int, seed: int = 12) -> list[str]:
    """``k`` lemmas of ``pos`` drawn from all of WordNet with a fixed seed (words as users
    may ask them: mostly rare ones, multiword lemmas among them)."""
    return random.Random(seed).sample(sorted(lexicon.data.index[pos]), k)

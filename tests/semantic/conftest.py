"""Fixtures of the semantic tests: one loaded WordNet, the grocery categories, an open store
and layer on the session's real MongoDB wire-protocol server (``mongo_uri``)."""

from __future__ import annotations

import contextlib
import threading
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field

import pytest

from anchoring.model import Anchor
from anchoring.sim.grocery import generate_anchors, load_catalogue
from semantic.lexicon import Lexicon
from semantic.lexicon_cache import load_lexicon
from semantic.ontology import Ontology
from semantic.ranking import CategoryRef
from semantic.wordnet import WordNet

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from pymongo import monitoring


@pytest.fixture(scope="session")
def wordnet() -> WordNet:
    """One WordNet for the session (loading takes a few seconds)."""
    wn = WordNet()
    wn.load()
    return wn


@pytest.fixture(scope="session")
def lexicon() -> Lexicon:
    """The compiled lexicon (read from var/cache/lexicon, compiled there on a first run)."""
    return load_lexicon(WordNet())


@pytest.fixture(scope="session")
def warm_wordnet(wordnet: WordNet) -> WordNet:
    """The session WordNet with every synset parsed: NLTK at its fastest (the baseline)."""
    wordnet.read_all()
    return wordnet


@pytest.fixture(scope="session")
def grocery() -> list[CategoryRef]:
    """The 128 categories of the simulated grocery space."""
    return [CategoryRef(c.category, c.synset) for c in load_catalogue().categories]


@pytest.fixture(scope="session")
def memory_ontology(wordnet: WordNet, grocery: list[CategoryRef]) -> Ontology:
    """An ontology without database holding the records of every grocery category."""
    import asyncio

    ontology = Ontology(None, wordnet)
    asyncio.run(ontology.ensure([r.synset for r in grocery]))
    return ontology


@pytest.fixture(scope="session")
def small_space() -> list[Anchor]:
    """A 512-anchor grocery space (every category present)."""
    return generate_anchors(512, seed=3)


@dataclass
class CommandCounter(monitoring.CommandListener):
    """Counts the MongoDB commands of every client created after registration."""

    active: bool = False
    commands: list[tuple[str, str]] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def started(self, event: monitoring.CommandStartedEvent) -> None:
        if self.active:
            collection = event.command.get(event.command_name, "")
            with self.lock:
                self.commands.append((event.command_name, str(collection)))

    def succeeded(self, event: monitoring.CommandSucceededEvent) -> None:
        pass

    def failed(self, event: monitoring.CommandFailedEvent) -> None:
        pass

    @contextlib.contextmanager
    def counting(self) -> Iterator[list[tuple[str, str]]]:
        self.commands = []
        self.active = True
        try:
            yield self.commands
        finally:
            self.active = False


_COUNTER = CommandCounter()
monitoring.register(_COUNTER)


@pytest.fixture
def mongo_commands() -> CommandCounter:
    return _COUNTER

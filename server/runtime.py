"""What one server process holds while it runs: the store, the hub and their helpers."""

from __future__ import annotations

from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from typing import Any

from anchoring.model import Anchor, FloatArray
from anchoring.store import AnchorStore
from server.metrics import Metrics
from server.rosbridge.hub import Hub
from server.wire import SummaryCache

SynsetResolver = Callable[[str], str | None]
Annotator = Callable[[list[Anchor]], Awaitable[list[Anchor]]]
LemmaSource = Callable[[str], list[tuple[str, int | None]] | None]
"""A synset's lemma names, each with the rank of the synset among that lemma's noun senses
(1 = its first sense; ``None`` unknown)."""


@dataclass
class Runtime:
    store: AnchorStore
    hub: Hub
    summaries: SummaryCache
    metrics: Metrics
    resolvers: list[SynsetResolver] = field(default_factory=list)
    annotators: list[Annotator] = field(default_factory=list)
    lemma_sources: list[LemmaSource] = field(default_factory=list)
    closers: list[Callable[[], Awaitable[None]]] = field(default_factory=list)
    services: dict[str, Any] = field(default_factory=dict)
    ready_hooks: list[Callable[[], Awaitable[None]]] = field(default_factory=list)
    """Awaited once the anchor space is loaded (and seeded), before the server serves."""
    health: dict[str, Callable[[], str]] = field(default_factory=dict)
    """Component -> its state for ``/health`` (``ready``, ``loading``, ``degraded``)."""

    async def annotate(self, anchors: list[Anchor]) -> list[Anchor]:
        """Anchors about to be written, with what the plugins add (hypernym paths)."""
        for annotator in self.annotators:
            anchors = await annotator(anchors)
        return anchors

    def lemmas_of(self, synset: str, category: str) -> list[tuple[str, int | None]]:
        """The lemma names of a category's synset with their sense ranks (WordNet, via the
        semantic layer); just the category's name when no plugin knows the synset."""
        for source in self.lemma_sources:
            lemmas = source(synset)
            if lemmas:
                return lemmas
        return [(category, None)]

    def synset_of(self, category: str) -> str | None:
        """The synset of a class symbol: from the anchor space, else from the resolvers
        (the semantic layer registers a WordNet one)."""
        for info in self.store.index.categories():
            if info.category == category and info.synset:
                return info.synset
        for resolve in self.resolvers:
            synset = resolve(category)
            if synset:
                return synset
        return None

    def color_of(self, histogram: FloatArray | None) -> str | None:
        """The colour predicate of an HSV histogram (the §4.3.1 SVM), or ``None``."""
        if histogram is None:
            return None
        from anchoring.grounding.color import default_color_grounder

        return default_color_grounder().ground_histogram(histogram).value

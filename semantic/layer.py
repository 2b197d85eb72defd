"""The semantic layer: the four services the server maps to ``/semantic/*`` and REST.

``SemanticLayer(store, config)``; ``await layer.start()`` / ``await layer.close()``:

* :meth:`SemanticLayer.request` — ``/semantic/request`` ``{noun?, verb?, limit?}``;
* :meth:`SemanticLayer.similarity` — ``/semantic/similarity`` ``{a, b}``;
* :meth:`SemanticLayer.ancestor` — ``/semantic/ancestor`` ``{words: [...]}``;
* :meth:`SemanticLayer.affordances` — ``/semantic/affordances`` ``{word}``.

Hot path: the first request for a word resolves it (MongoDB ``ontology_words`` by ``_id``,
else a WordNet Search) and ranks the categories present; the ranking is cached per
(noun, verb) until the set of categories changes. Later requests read only memory: the
ranking, and each category's most recently seen anchors (:class:`~semantic.anchors.AnchorView`).

*Find*: a store listener sees every acknowledged write; the synsets of newly anchored
categories are added to the ontology in the background and each anchor's multikey
``hypernyms`` field is set (``store.set_hypernyms`` for a few anchors, otherwise small write
batches with pauses, since a replace on FerretDB costs about a collection scan). Producers
can fill the field themselves with :meth:`SemanticLayer.annotate` before writing.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from enum import StrEnum
from pathlib import Path
from typing import Any

from anchoring.errors import AnchoringError
from anchoring.model import Anchor
from anchoring.store import AnchorStore
from anchoring.store.batch import AnchorChange, WriteBatch
from anchoring.store.index import AnchorQuery
from semantic import relations
from semantic.affordance import (
    GlossIndex,
    LemmaIndex,
    combine,
    noun_verbs,
    rank_verb,
    verb_scores,
)
from semantic.anchors import AnchorView, PresentCategories
from semantic.answers import (
    AffordanceResult,
    AffordedAction,
    AffordedObject,
    AncestorResult,
    Answer,
    Candidate,
    CategoryMatch,
    Location,
    Sense,
    SimilarityResult,
    phrase,
)
from semantic.closures import CategoryClosures
from semantic.conceptnet.cache import ConceptNetCache
from semantic.conceptnet.client import DEFAULT_URL, ConceptNetClient
from semantic.conceptnet.model import Edge, Rel
from semantic.concepts import Concept
from semantic.errors import InvalidRequest, LexiconError, WordNetUnavailableError
from semantic.lexicon import Lexicon
from semantic.ontology import Ontology
from semantic.ranking import AnswerType, RankConfig, Ranking, closures_of, rank_noun
from semantic.resolve import SearchLimits, WordEntry
from semantic.text import Rejection, WordForm, clean_word
from semantic.wordnet import WordNet

log = logging.getLogger(__name__)


@dataclass(frozen=True, slots=True)
class SemanticConfig:
    """Settings of the semantic layer.

    Attributes:
        default_limit: candidates of a request without ``limit``.
        max_limit: the largest ``limit`` honoured (larger ones are clamped).
        search: bounds of a WordNet Search.
        rank: thresholds of the ranking.
        maintain_hypernyms: keep the ``hypernyms`` field of anchors written after start
            current (Find).
        backfill_hypernyms: also fix the anchors loaded at start (a rewrite of every
            anchor without the field: slow on FerretDB; seed with :meth:`annotate`).
        hypernym_chunk: anchors per write batch when fixing the field.
        lexicon: answer from the compiled lexicon (:mod:`semantic.lexicon`), read at start
            from ``lexicon_dir`` (default ``<var>/cache/lexicon``) or compiled there once
            from NLTK; without it a word's first request searches NLTK (slow).
        lexicon_dir: where the lexicon file lives.
        preload_wordnet: without a lexicon, load NLTK's WordNet in the background at start.
        conceptnet_online: ask the ConceptNet REST API (in the background) for verbs and
            nouns the cache does not know.
        conceptnet_url: the API root.
        recent_depth: most recent anchors remembered per category.
        ranking_cache: rankings kept (least recently used dropped).
    """

    default_limit: int = 10
    max_limit: int = 100
    search: SearchLimits = field(default_factory=SearchLimits)
    rank: RankConfig = field(default_factory=RankConfig)
    maintain_hypernyms: bool = True
    backfill_hypernyms: bool = False
    hypernym_chunk: int = 8
    lexicon: bool = True
    lexicon_dir: Path | None = None
    preload_wordnet: bool = True
    conceptnet_online: bool = False
    conceptnet_url: str = DEFAULT_URL
    recent_depth: int = 100
    ranking_cache: int = 10000


@dataclass(frozen=True, slots=True)
class LayerCounters:
    """Work done so far, for tests and benchmarks (differences over a request say what it
    cost). ``nltk_*`` are NLTK's reader (calls and data-file reads); ``lexicon_*`` the
    compiled lexicon's word lookups, Searches and records made; ``closure_queries`` the
    vectorised path-length queries (one per query synset, never per category);
    ``closure_builds`` the distance matrices built (one per set of categories);
    ``anchors_scanned`` the anchors visited to pick candidates (never per request once a
    category's recent anchors are known)."""

    nltk_calls: int
    nltk_file_reads: int
    lexicon_lookups: int
    lexicon_searches: int
    records_built: int
    closure_queries: int
    closure_builds: int
    anchors_scanned: int

    def minus(self, other: LayerCounters) -> LayerCounters:
        return LayerCounters(
            *(getattr(self, f.name) - getattr(other, f.name) for f in fields(self))
        )


class SemanticState(StrEnum):
    """What the layer can answer now (``/health`` shows it)."""

    LOADING = "loading"  # the lexicon is being read (or compiled): answers may be slow
    READY = "ready"  # any WordNet noun or verb is answered from memory
    DEGRADED = "degraded"  # no lexicon: new words need NLTK, or the stored ontology only


@dataclass(frozen=True, slots=True)
class _Cached:
    version: int
    ranking: Ranking


class SemanticLayer:
    """WordNet ontology, ConceptNet affordances and answers over an open :class:`AnchorStore`."""

    def __init__(
        self,
        store: AnchorStore,
        config: SemanticConfig | None = None,
        *,
        wordnet: WordNet | None = None,
    ) -> None:
        self.store = store
        self.config = config or SemanticConfig()
        self.wordnet = wordnet or WordNet()
        self.view = AnchorView(lambda: store.index, depth=self.config.recent_depth)
        self.ontology: Ontology | None = None
        self.conceptnet: ConceptNetCache | None = None
        self._client: ConceptNetClient | None = None
        self._rankings: OrderedDict[tuple[str | None, str | None], _Cached] = OrderedDict()
        self._lemma_index: tuple[int, LemmaIndex] | None = None
        self._closure_matrix: tuple[int, CategoryClosures] | None = None
        self._gloss_index: tuple[int, GlossIndex] | None = None
        self._closure_queries = 0  # of matrices replaced since
        self._closure_builds = 0
        self._ensured_version = -1
        self._hypernyms: dict[str, tuple[str, ...]] = {}
        self._pending: set[str] = set()
        self._wake = asyncio.Event()
        self._idle = asyncio.Event()
        self._idle.set()
        self._tasks: set[asyncio.Task[Any]] = set()
        self._worker: asyncio.Task[None] | None = None
        self._started = False
        self.lexicon: Lexicon | None = None
        self.state = SemanticState.LOADING
        self._ready = asyncio.Event()

    # -- lifecycle -------------------------------------------------------------------------

    async def start(self) -> None:
        """Attach to the store: ontology collections, listener, background work.

        Raises:
            StoreError: the store is not open.
            OntologyStoreError: the ontology indexes cannot be created.
        """
        if self._started:
            return
        db = self.store.db
        self.ontology = Ontology(db, self.wordnet, self.config.search)
        await self.ontology.start()
        if self.config.conceptnet_online:
            self._client = ConceptNetClient(self.config.conceptnet_url)
        self.conceptnet = ConceptNetCache(db, self._client)
        self.store.add_listener(self._on_changes)
        if self.config.maintain_hypernyms:
            self.store.add_hook(self._fill_hypernyms)
        self._started = True
        if self.config.lexicon:
            self._spawn(self._load_lexicon())
        else:
            self._degrade()
        if self.config.maintain_hypernyms:
            self._worker = asyncio.create_task(self._hypernym_loop(), name="semantic-find")
            if self.config.backfill_hypernyms:
                self._pending.update(self.view.present().synsets)
                self._kick()

    async def close(self) -> None:
        if not self._started:
            return
        self._started = False
        with contextlib.suppress(ValueError):
            self.store.remove_listener(self._on_changes)
        with contextlib.suppress(ValueError):
            self.store.remove_hook(self._fill_hypernyms)
        tasks = [*self._tasks, *([self._worker] if self._worker else [])]
        for task in tasks:
            task.cancel()
        for task in tasks:
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await task
        self._worker = None
        if self.ontology is not None:
            await self.ontology.close()
        if self._client is not None:
            self._client.close()

    async def __aenter__(self) -> SemanticLayer:
        await self.start()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    async def flush(self) -> None:
        """Wait until the ontology is written and every anchor's hypernyms are current."""
        await self._idle.wait()
        if self.ontology is not None:
            await self.ontology.flush()

    def _spawn(self, coro: Any) -> None:
        task = asyncio.create_task(coro)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    async def wait_ready(self) -> SemanticState:
        """Wait until the lexicon is loaded (or known to be unavailable); return the state."""
        await self._ready.wait()
        return self.state

    async def _load_lexicon(self) -> None:
        # Imported here: ``python -m semantic.lexicon_cache`` must not find itself imported
        # by the package first.
        from semantic.lexicon_cache import load_lexicon

        ontology, _ = self._require()
        try:
            # A throwaway reader: compiling (first start only) loads every synset into it.
            lexicon: Lexicon = await ontology.run_wordnet(
                load_lexicon, self.wordnet.unloaded_copy(), self.config.lexicon_dir
            )
            self.lexicon = lexicon
            ontology.lexicon = lexicon
            await self.warm()
            self.state = SemanticState.READY
            self._ready.set()
        except (WordNetUnavailableError, LexiconError, OSError) as exc:
            log.warning("no WordNet lexicon (%s): new words need NLTK", exc)
        finally:
            if not self._ready.is_set():  # never leave wait_ready() hanging
                self._degrade()

    def _degrade(self) -> None:
        self.state = SemanticState.DEGRADED
        self._ready.set()
        if self.config.preload_wordnet and not self.wordnet.loaded:
            self._spawn(self._preload())

    async def warm(self) -> None:
        """Do now the per-category work of a first request: the categories' records, their
        closure matrix and lemma index, and each category's most recent anchors (one pass
        over the anchors). The server calls it once the anchor space is loaded."""
        self.view.invalidate()
        present = await self._present()
        self._closures(present)
        self._lemmas(present)
        self._glosses(present)
        for ref in present.refs:
            self.view.recent(ref.category, self.view.depth)

    async def _preload(self) -> None:
        assert self.ontology is not None
        try:
            await self.ontology.preload_wordnet()
        except WordNetUnavailableError as exc:
            log.warning("%s (answers come from the stored ontology only)", exc)

    def noun_senses(self, word: str) -> list[str]:
        """Noun senses of ``word``, most frequent first, from the lexicon (or a loaded
        WordNet); empty when neither is there (never loads anything)."""
        if self.lexicon is not None:
            return self.lexicon.senses(word, "n")
        return self.wordnet.senses(word, "n") if self.wordnet.loaded else []

    def _require(self) -> tuple[Ontology, ConceptNetCache]:
        if self.ontology is None or self.conceptnet is None or not self._started:
            raise InvalidRequest("the semantic layer is not started")
        return self.ontology, self.conceptnet

    # -- Find: the ontology follows the anchor space ------------------------------------------

    def _on_changes(self, changes: Sequence[AnchorChange]) -> None:
        self.view.on_changes(changes)
        if not self.config.maintain_hypernyms:
            return
        for change in changes:
            anchor = change.anchor
            if anchor is None or not anchor.synset:
                continue
            expected = self._hypernyms.get(anchor.synset)
            if expected is None or anchor.hypernyms != expected:
                self._pending.add(anchor.synset)
        if self._pending:
            self._kick()

    def _fill_hypernyms(self, anchors: list[Anchor]) -> list[Anchor]:
        """The commit hook: anchors about to be written get their hypernym paths, so that
        a new anchor is written once. Synsets not in the ontology yet are left to the
        background loop (which fetches them and writes the field afterwards)."""
        out = anchors
        for i, anchor in enumerate(anchors):
            if not anchor.synset:
                continue
            hypernyms = self.hypernyms_of(anchor.synset)
            if hypernyms is not None and anchor.hypernyms != hypernyms:
                if out is anchors:
                    out = list(anchors)
                out[i] = anchor.replace(hypernyms=hypernyms)
        return out

    def _kick(self) -> None:
        self._idle.clear()
        self._wake.set()

    def hypernyms_of(self, synset: str) -> tuple[str, ...] | None:
        """The hypernym-path field for anchors of ``synset`` (every ancestor, nearest
        first), if the synset is in the ontology (memory only)."""
        cached = self._hypernyms.get(synset)
        if cached is not None:
            return cached
        record = self.ontology.record(synset) if self.ontology is not None else None
        if record is None:
            return None
        dist = record.distances()
        value = tuple(
            sorted(
                (n for n in dist if n != synset and not n.startswith("*")),
                key=lambda n: (dist[n], n),
            )
        )
        self._hypernyms[synset] = value
        return value

    async def annotate(self, anchors: Sequence[Anchor]) -> list[Anchor]:
        """The anchors with their ``hypernyms`` field filled (for seeding and imports, so
        that nothing has to be rewritten later). Unknown synsets are left as they are.

        Raises:
            WordNetUnavailableError: a synset is in neither the ontology nor WordNet.
        """
        ontology, _ = self._require()
        synsets = sorted({a.synset for a in anchors if a.synset})
        for synset in synsets:
            with contextlib.suppress(KeyError):
                await ontology.ensure([synset])
        out = []
        for anchor in anchors:
            hypernyms = self.hypernyms_of(anchor.synset) if anchor.synset else None
            if hypernyms is not None and anchor.hypernyms != hypernyms:
                out.append(anchor.replace(hypernyms=hypernyms))
            else:
                out.append(anchor)
        return out

    async def _hypernym_loop(self) -> None:
        assert self.ontology is not None
        delay = 1.0
        while True:
            await self._wake.wait()
            self._wake.clear()
            while self._pending:
                synset = self._pending.pop()
                try:
                    await self.ontology.ensure([synset])
                except (KeyError, WordNetUnavailableError) as exc:
                    log.info("no ontology record for anchored synset %r: %s", synset, exc)
                    continue
                hypernyms = self.hypernyms_of(synset)
                if hypernyms is None:
                    continue
                try:
                    await self._set_hypernyms(synset, hypernyms)
                    delay = 1.0
                except AnchoringError as exc:
                    log.warning(
                        "could not set the hypernyms of %s anchors (%s); retrying in %.0fs",
                        synset,
                        exc,
                        delay,
                    )
                    self._pending.add(synset)
                    await asyncio.sleep(delay)
                    delay = min(delay * 2, 60.0)
            if not self._pending:
                self._idle.set()

    async def _set_hypernyms(self, synset: str, hypernyms: tuple[str, ...]) -> None:
        """Set the field on every anchor of ``synset`` that lacks it, a few at a time.

        Raises:
            AnchoringError: a write failed (the rest is retried later).
        """
        chunk = max(1, self.config.hypernym_chunk)
        while True:
            index = self.store.index
            stale = [
                a
                for s in index.symbols(AnchorQuery(synset=synset))
                if (a := index.get(s)) is not None and a.hypernyms != hypernyms
            ]
            if not stale:
                return
            if len(stale) <= chunk:
                await self.store.set_hypernyms(synset, hypernyms)
                return

            def with_hypernyms(anchor: Anchor) -> Anchor:
                return anchor.replace(hypernyms=hypernyms)

            batch = WriteBatch()
            for anchor in stale[:chunk]:
                batch.update(with_hypernyms(anchor), rebase=with_hypernyms)
            await self.store.apply(batch)
            await asyncio.sleep(0)  # let requests and perception writes in between

    async def _present(self) -> PresentCategories:
        """The categories present, with their records in memory."""
        ontology, _ = self._require()
        present = self.view.present()
        if present.version != self._ensured_version:
            missing = [s for s in present.synsets if ontology.record(s) is None]
            for synset in missing:
                try:
                    await ontology.ensure([synset])
                except KeyError:
                    log.info("category synset %r is not in WordNet", synset)
            self._ensured_version = present.version
        return present

    def _lemmas(self, present: PresentCategories) -> LemmaIndex:
        ontology, _ = self._require()
        if self._lemma_index is None or self._lemma_index[0] != present.version:
            index = LemmaIndex.build(present.refs, ontology.records, self.config.rank.too_general)
            self._lemma_index = (present.version, index)
        return self._lemma_index[1]

    def _glosses(self, present: PresentCategories) -> GlossIndex:
        ontology, _ = self._require()
        if self._gloss_index is None or self._gloss_index[0] != present.version:
            index = GlossIndex.build(present.refs, ontology.records, self.config.rank.too_general)
            self._gloss_index = (present.version, index)
        return self._gloss_index[1]

    def _closures(self, present: PresentCategories) -> CategoryClosures:
        """The categories' hypernym closures as one matrix, once per set of categories."""
        ontology, _ = self._require()
        if self._closure_matrix is None or self._closure_matrix[0] != present.version:
            if self._closure_matrix is not None:
                self._closure_queries += self._closure_matrix[1].queries
            closures = closures_of(present.refs, ontology.records)
            self._closure_matrix = (present.version, closures)
            self._closure_builds += 1
        return self._closure_matrix[1]

    def counters(self) -> LayerCounters:
        """The work counters (see :class:`LayerCounters`)."""
        ontology = self.ontology
        lexicon = self.lexicon
        matrix = self._closure_matrix
        return LayerCounters(
            nltk_calls=self.wordnet.calls,
            nltk_file_reads=self.wordnet.file_reads,
            lexicon_lookups=lexicon.lookups if lexicon is not None else 0,
            lexicon_searches=ontology.lexicon_searches if ontology is not None else 0,
            records_built=lexicon.records_built if lexicon is not None else 0,
            closure_queries=self._closure_queries + (matrix[1].queries if matrix else 0),
            closure_builds=self._closure_builds,
            anchors_scanned=self.view.scanned,
        )

    # -- /semantic/request ---------------------------------------------------------------------

    def _limit(self, limit: object) -> int:
        if limit is None:
            return self.config.default_limit
        if isinstance(limit, bool) or not isinstance(limit, int):
            raise InvalidRequest(f"limit must be an integer, got {type(limit).__name__}")
        return max(1, min(limit, self.config.max_limit))

    async def request(
        self, noun: object = None, verb: object = None, limit: object = None
    ) -> Answer:
        """Answer a request for a noun and/or a verb with the anchors that fit best.

        Unknown, empty, huge, non-string or non-English words give ``answer_type: none``
        with a reason.

        Raises:
            InvalidRequest: ``limit`` is not an integer, or the layer is not started.
            WordNetUnavailableError: a word needs a Search and there is no WordNet.
        """
        count = self._limit(limit)
        n = clean_word(noun, field="noun") if noun is not None else None
        v = clean_word(verb, field="verb") if verb is not None else None
        shown_noun = noun if isinstance(noun, str) else None
        shown_verb = verb if isinstance(verb, str) else None
        if n is None and v is None:
            return self._none(None, None, "give a noun or a verb")
        rejected = [x.reason for x in (n, v) if isinstance(x, Rejection)]
        if rejected:
            return self._none(shown_noun, shown_verb, "; ".join(rejected))
        assert not isinstance(n, Rejection)
        assert not isinstance(v, Rejection)
        present = await self._present()
        key = (n.key if n else None, v.key if v else None)
        cached = self._rankings.get(key)
        if cached is not None and cached.version == present.version:
            self._rankings.move_to_end(key)
            ranking = cached.ranking
        else:
            ranking = await self._rank(n, v, present)
            self._rankings[key] = _Cached(present.version, ranking)
            if len(self._rankings) > self.config.ranking_cache:
                self._rankings.popitem(last=False)
        given = n or v
        word = given.key if given is not None else ""
        return self._answer(
            ranking, present, noun=shown_noun, verb=shown_verb, word=word, limit=count
        )

    async def _rank(
        self, n: WordForm | None, v: WordForm | None, present: PresentCategories
    ) -> Ranking:
        ontology, _ = self._require()
        records = ontology.records
        closures = self._closures(present)
        noun_ranking = None
        if n is not None:
            noun_entry = await ontology.word(n.key, "n")
            noun_ranking = rank_noun(
                noun_entry, present.refs, records, self.config.rank, closures=closures
            )
        if v is None:
            assert noun_ranking is not None
            return noun_ranking
        verb_entry = await ontology.word(v.key, "v")
        edges = await self._verb_edges(verb_entry)
        lemmas = self._lemmas(present)
        verb_ranking = rank_verb(
            verb_entry,
            present.refs,
            records,
            lemmas=lemmas,
            edges=edges,
            config=self.config.rank,
            closures=closures,
            glosses=self._glosses(present),
        )
        if noun_ranking is None:
            return verb_ranking
        scores = verb_scores(
            verb_entry,
            present.refs,
            records,
            lemmas=lemmas,
            edges=edges,
            config=self.config.rank,
            closures=closures,
            glosses=self._glosses(present),
        )
        return combine(
            noun_ranking,
            verb_entry,
            verb_ranking,
            scores=scores,
            records=records,
            config=self.config.rank,
        )

    async def _verb_edges(self, entry: WordEntry) -> list[Edge]:
        _, conceptnet = self._require()
        terms = list(dict.fromkeys([entry.key, entry.form]))
        found = await conceptnet.get(terms)
        if self.config.conceptnet_online:
            for term in terms:
                if term not in found:
                    self._spawn(self._fetch_and_forget(term))
        edges: list[Edge] = []
        for term in terms:
            item = found.get(term)
            if item is not None:
                edges.extend(item.incoming)
        return edges

    async def _fetch_and_forget(self, term: str) -> None:
        _, conceptnet = self._require()
        got = await conceptnet.fetch(term)
        if got is not None:
            for key in [k for k in self._rankings if term in k]:
                del self._rankings[key]

    def _none(self, noun: str | None, verb: str | None, reason: str) -> Answer:
        word = noun or verb or ""
        return Answer(
            AnswerType.NONE,
            noun,
            verb,
            None,
            (),
            (),
            (),
            phrase(AnswerType.NONE, word, None, shown=(), total=0, reason=reason),
            reason,
        )

    def _answer(
        self,
        ranking: Ranking,
        present: PresentCategories,
        *,
        noun: str | None,
        verb: str | None,
        word: str,
        limit: int,
    ) -> Answer:
        ontology, _ = self._require()
        records = ontology.records
        counts = present.counts
        candidates: list[Candidate] = []
        ranked = ranking.ranked
        i = 0
        # Same score: take anchors round robin over the categories, so that an ancestor
        # answer shows its variety ("pasta-3, bread-1 and 2 more").
        while i < len(ranked) and len(candidates) < limit:
            j = i
            while j < len(ranked) and abs(ranked[j].score - ranked[i].score) < 1e-9:
                j += 1
            group = ranked[i:j]
            per = max(1, -(-(limit - len(candidates)) // len(group)))
            lists = [self.view.recent(item.category, per) for item in group]
            depth = 0
            while len(candidates) < limit and any(depth < len(a) for a in lists):
                for item, anchors in zip(group, lists, strict=True):
                    if depth < len(anchors) and len(candidates) < limit:
                        a = anchors[depth]
                        candidates.append(
                            Candidate(
                                a.symbol,
                                a.category,
                                a.synset,
                                round(item.score, 4),
                                a.color,
                                a.size,
                                a.location,
                                a.room,
                                item.relation.value,
                                item.role.value if item.role is not None else None,
                            )
                        )
                depth += 1
            i = j
        categories = tuple(
            CategoryMatch(
                r.category,
                r.synset,
                round(r.score, 4),
                counts.get(r.category, 0),
                r.relation.value,
                r.role.value if r.role is not None else None,
                r.evidence,
            )
            for r in ranked[: max(limit, 10)]
        )
        senses = tuple(
            Sense(Concept.of(rec), rec.pos, s in ranking.used)
            for s in ranking.senses[:8]
            if (rec := records.get(s)) is not None
        )
        ancestor_record = records.get(ranking.ancestor) if ranking.ancestor else None
        ancestor = Concept.of(ancestor_record) if ancestor_record is not None else None
        tied_anchors = sum(counts.get(c, 0) for c in ranking.tied)
        total = sum(counts.get(r.category, 0) for r in ranked)
        answer_type = ranking.answer_type if candidates else AnswerType.NONE
        reason = (
            ranking.reason
            if candidates or ranking.answer_type is AnswerType.NONE
            else (f"{ranking.reason}; but no anchor is left")
        )
        shown_total = tied_anchors if answer_type is AnswerType.ANCESTOR else total
        sentence = phrase(
            answer_type, word, ancestor, shown=candidates, total=shown_total, reason=reason
        )
        return Answer(
            answer_type,
            noun,
            verb,
            ancestor,
            tuple(candidates),
            categories,
            senses,
            sentence,
            reason,
            len(ranking.tied),
            tied_anchors,
            total,
        )

    # -- /semantic/similarity, /semantic/ancestor ---------------------------------------------

    async def similarity(self, a: object, b: object) -> SimilarityResult:
        """Eq. 6.1 between the closest senses of ``a`` and ``b`` (words or synset names).

        Raises:
            InvalidRequest: the layer is not started.
            WordNetUnavailableError: a Search was needed and there is no WordNet.
        """
        ontology, _ = self._require()
        return await relations.similarity(ontology, a, b)

    async def ancestor(self, words: object) -> AncestorResult:
        """The lowest common ancestor of words or synset names (the senses that share the
        deepest one are chosen).

        Raises:
            InvalidRequest: ``words`` is not a list, or the layer is not started.
            WordNetUnavailableError: a Search was needed and there is no WordNet.
        """
        ontology, _ = self._require()
        return await relations.ancestor(ontology, words)

    # -- /semantic/affordances ------------------------------------------------------------------

    async def affordances(self, word: object) -> AffordanceResult:
        """What a word affords: as a verb, the present categories that afford it; as a
        noun, the actions its things afford and where they are kept (ConceptNet AtLocation).

        Raises:
            InvalidRequest: the layer is not started.
            WordNetUnavailableError: a Search was needed and there is no WordNet.
        """
        ontology, conceptnet = self._require()
        cleaned = clean_word(word, field="word")
        if isinstance(cleaned, Rejection):
            return AffordanceResult(
                word if isinstance(word, str) else repr(word), (), (), (), cleaned.reason
            )
        present = await self._present()
        records = ontology.records
        verb_entry = await ontology.word(cleaned.key, "v")
        noun_entry = await ontology.word(cleaned.key, "n")
        objects: list[AffordedObject] = []
        if verb_entry.senses:
            edges = await self._verb_edges(verb_entry)
            ranking = rank_verb(
                verb_entry,
                present.refs,
                records,
                lemmas=self._lemmas(present),
                edges=edges,
                config=self.config.rank,
                closures=self._closures(present),
                glosses=self._glosses(present),
            )
            objects = [
                AffordedObject(
                    r.category,
                    r.synset,
                    round(r.score, 4),
                    r.role.value if r.role is not None else None,
                    r.evidence,
                    present.counts.get(r.category, 0),
                )
                for r in ranking.ranked[:50]
            ]
        terms = list(dict.fromkeys([cleaned.key, noun_entry.form]))
        found = await conceptnet.get(terms)
        out_edges = [e for t in terms if (te := found.get(t)) for e in te.out]
        senses = [r for s in noun_entry.senses[:3] if (r := records.get(s)) is not None]
        actions = [
            AffordedAction(a.verb, a.score, a.role.value, a.source)
            for a in noun_verbs(senses, records, out_edges, self.config.rank.too_general)[:30]
        ]
        locations = sorted(
            (
                Location(e.end, round(e.weight, 3), f"conceptnet:{e.rel}")
                for e in out_edges
                if e.rel == Rel.AT_LOCATION.value
            ),
            key=lambda loc: (-loc.weight, loc.location),
        )
        reason = ""
        if not objects and not actions and not locations:
            known = verb_entry.senses or noun_entry.senses
            reason = (
                f"nothing known affords {cleaned.text!r}"
                if known
                else f"unknown word {cleaned.text!r} (not in WordNet 3.0)"
            )
        return AffordanceResult(
            cleaned.text, tuple(objects), tuple(actions), tuple(locations), reason
        )

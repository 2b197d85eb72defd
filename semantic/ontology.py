"""The ontology: synset records and resolved words, in memory and in MongoDB.

Two collections of the anchor-space database hold it (DESIGN.md "MongoDB" constraints:
reads by ``_id`` only, inserts in batches, no nested arrays, a timeout on every call):

* ``ontology``: one document per synset reached (``SynsetRecord.to_doc``: lemma names,
  definition, direct hypernyms and hyponyms, every hypernym path, the multikey-indexed
  ``ancestors``, depth, derivational links, verb frames, gloss words);
* ``ontology_words``: one document per resolved word (``n:food``, ``v:eat``) with its senses,
  backoff levels, compounds and verb evidence.

With the compiled :class:`~semantic.lexicon.Lexicon` attached (the normal case), a word
not in memory is resolved by a *Search* over the lexicon, in memory and in about a
millisecond, and records come from it too: no database read, no NLTK. What goes to MongoDB
then is the ontology of the anchor space: the records that :meth:`Ontology.ensure` brings
in (categories anchored and their hypernym closure, written once); a Search's exploration
is not written, since the lexicon recomputes it faster than a read.

Without a lexicon (no WordNet corpus on this machine, or before it is loaded) *Request*
reads memory first, then these documents by ``_id``, and runs *Search*
(:func:`semantic.resolve.search`, on the WordNet thread) only for what is in neither, and
writes what it found.

Writes go behind: answers never wait for MongoDB; :meth:`Ontology.flush` waits for them.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import logging
import warnings
from collections.abc import Iterable
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Final

from semantic.concepts import SynsetRecord
from semantic.errors import OntologyStoreError
from semantic.lexicon import Lexicon
from semantic.resolve import SearchLimits, WordEntry, entry_id, search
from semantic.wordnet import WordNet

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import pymongo
    from pymongo import errors as mongo_errors
    from pymongo.asynchronous.database import AsyncDatabase

log = logging.getLogger(__name__)

ONTOLOGY: Final = "ontology"
WORDS: Final = "ontology_words"
INSERT_CHUNK: Final = 256
_DUPLICATE_KEY: Final = 11000
_READ_CONCURRENCY: Final = 8


class Ontology:
    """Synset records and word entries, with MongoDB persistence, the compiled lexicon
    and a WordNet (NLTK) fallback.

    ``db`` may be ``None`` (memory, lexicon and WordNet only). Counters: ``db_reads``
    (documents asked for), ``searches`` (Search runs on NLTK), ``lexicon_searches``
    (Search runs on the lexicon), and the WordNet's and lexicon's own counters.
    """

    def __init__(
        self,
        db: AsyncDatabase[dict[str, Any]] | None,
        wordnet: WordNet,
        limits: SearchLimits | None = None,
        *,
        lexicon: Lexicon | None = None,
    ) -> None:
        self.db = db
        self.wordnet = wordnet
        self.limits = limits or SearchLimits()
        self.lexicon = lexicon
        self.records: dict[str, SynsetRecord] = {}
        self.words: dict[str, WordEntry] = {}
        self.db_reads = 0
        self.searches = 0
        self.lexicon_searches = 0
        self._missing: set[tuple[str, str]] = set()  # (collection, _id) absent from MongoDB
        self._executor = ThreadPoolExecutor(1, thread_name_prefix="wordnet")
        self._inflight: dict[str, asyncio.Future[WordEntry]] = {}
        self._pending_records: dict[str, dict[str, Any]] = {}
        self._persisted: set[str] = set()  # records known to be in MongoDB or queued
        self._unchecked: set[str] = set()  # queued records that may already be stored
        self._pending_words: dict[str, dict[str, Any]] = {}
        self._wake = asyncio.Event()
        self._idle = asyncio.Event()
        self._idle.set()
        self._writer: asyncio.Task[None] | None = None
        self._read_slots = asyncio.Semaphore(_READ_CONCURRENCY)

    # -- lifecycle -------------------------------------------------------------------------

    async def start(self) -> None:
        """Create the indexes and start the write-behind task.

        Raises:
            OntologyStoreError: MongoDB refused the indexes or cannot be reached.
        """
        if self.db is not None:
            try:
                await self.db[ONTOLOGY].create_index(
                    [("ancestors", pymongo.ASCENDING)], name="ancestors"
                )
                await self.db[ONTOLOGY].create_index([("lemmas", pymongo.ASCENDING)], name="lemmas")
            except mongo_errors.PyMongoError as exc:
                raise OntologyStoreError(f"cannot create the ontology indexes: {exc}") from exc
        if self._writer is None:
            self._writer = asyncio.create_task(self._write_loop(), name="ontology-writer")

    async def close(self) -> None:
        """Write what is pending (bounded by the database timeout) and stop."""
        with contextlib.suppress(Exception):
            await asyncio.wait_for(self.flush(), timeout=30.0)
        if self._writer is not None:
            self._writer.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._writer
            self._writer = None
        self._executor.shutdown(wait=False, cancel_futures=True)

    async def preload_wordnet(self) -> None:
        """Load WordNet on its thread now, so that the first Search does not wait for it.

        Raises:
            WordNetUnavailableError: no WordNet corpus.
        """
        loop = asyncio.get_running_loop()
        await loop.run_in_executor(self._executor, self.wordnet.load)

    async def run_wordnet(self, fn: Any, *args: Any) -> Any:
        """Run ``fn(*args)`` on the WordNet thread (NLTK's reader is not thread-safe)."""
        loop = asyncio.get_running_loop()
        return await loop.run_in_executor(self._executor, fn, *args)

    # -- reads -----------------------------------------------------------------------------

    def record(self, name: str) -> SynsetRecord | None:
        """The record of ``name`` if it is in memory (never reads anything)."""
        return self.records.get(name)

    def cached_word(self, key: str, pos: str) -> WordEntry | None:
        return self.words.get(entry_id(key, pos))

    async def word(self, key: str, pos: str) -> WordEntry:
        """The resolved word, from memory, else MongoDB, else a WordNet Search; the records
        of every synset it names are in memory when this returns.

        Raises:
            WordNetUnavailableError: a Search was needed and WordNet is missing.
        """
        doc_id = entry_id(key, pos)
        entry = self.words.get(doc_id)
        if entry is not None:
            return entry
        running = self._inflight.get(doc_id)
        if running is not None:
            shared: WordEntry = await asyncio.shield(running)
            return shared
        future: asyncio.Future[WordEntry] = asyncio.get_running_loop().create_future()
        self._inflight[doc_id] = future
        try:
            entry = await self._load_word(key, pos)
            self.words[doc_id] = entry
            future.set_result(entry)
            return entry
        except BaseException as exc:
            future.set_exception(exc)
            future.exception()  # mark retrieved: concurrent waiters re-raise it themselves
            raise
        finally:
            del self._inflight[doc_id]

    def word_now(self, key: str, pos: str) -> WordEntry | None:
        """The resolved word from memory or the lexicon, without waiting for anything;
        ``None`` when that needs MongoDB or NLTK (no lexicon attached)."""
        doc_id = entry_id(key, pos)
        entry = self.words.get(doc_id)
        if entry is None and self.lexicon is not None:
            entry = self._search_lexicon(self.lexicon, key, pos)
            self.words[doc_id] = entry
        return entry

    def _search_lexicon(self, lexicon: Lexicon, key: str, pos: str) -> WordEntry:
        self.lexicon_searches += 1
        # Hyponyms were fetched ahead for categories anchored later; the lexicon has them.
        limits = dataclasses.replace(self.limits, max_hyponyms=0)
        entry, records = search(lexicon, key, pos, limits, self.records)
        for record in records:
            self.records.setdefault(record.name, record)
        return entry

    async def _load_word(self, key: str, pos: str) -> WordEntry:
        if self.lexicon is not None:
            return self._search_lexicon(self.lexicon, key, pos)
        doc = await self._find_one(WORDS, entry_id(key, pos))
        if doc is not None:
            try:
                entry = WordEntry.from_doc(doc)
            except (KeyError, ValueError, TypeError):
                log.warning("ignoring a malformed ontology_words document %r", doc.get("_id"))
            else:
                await self.ensure(_entry_synsets(entry))
                return entry
        return await self._search(key, pos)

    async def _search(self, key: str, pos: str) -> WordEntry:
        self.searches += 1
        known = set(self.records)  # a copy: the dict may grow while the thread reads it
        found: tuple[WordEntry, list[SynsetRecord]] = await self.run_wordnet(
            search, self.wordnet, key, pos, self.limits, known
        )
        entry, records = found
        for record in records:
            if record.name not in self.records:
                self.records[record.name] = record
                self._queue_record(record)
        self._queue_word(entry)
        return entry

    async def ensure(self, names: Iterable[str], *, ancestors: bool = True) -> None:
        """Bring the records of ``names`` (and of their ancestors) into memory; they are
        written to MongoDB once (this is the anchor space's own ontology).

        Raises:
            WordNetUnavailableError: a record is in neither memory nor MongoDB and WordNet
                is missing.
            KeyError: a name is not a WordNet synset.
        """
        names = list(dict.fromkeys(names))
        if self.lexicon is not None:
            self._ensure_from_lexicon(self.lexicon, names, ancestors=ancestors)
            return
        wanted = [n for n in names if n not in self.records]
        if wanted:
            await self._fetch_records(wanted)
        if ancestors:
            more = {
                node
                for n in names
                if (r := self.records.get(n)) is not None
                for path in r.paths
                for node in path
                if node not in self.records
            }
            if more:
                await self._fetch_records(sorted(more))

    def _ensure_from_lexicon(self, lexicon: Lexicon, names: list[str], *, ancestors: bool) -> None:
        """Raises: KeyError: a name is not a synset (nothing is added then)."""
        wanted = [lexicon.record(n) for n in names]  # KeyError before anything changes
        for record in wanted:
            nodes = [record.name]
            if ancestors:
                nodes.extend(node for path in record.paths for node in path)
            for node in nodes:
                if node in self._persisted:
                    continue
                known = self.records.get(node)
                if known is None:
                    known = lexicon.record(node)
                    self.records[node] = known
                self._persisted.add(node)
                self._queue_record(known, check=True)

    async def _fetch_records(self, names: list[str]) -> None:
        docs = await asyncio.gather(*(self._find_one(ONTOLOGY, n) for n in names))
        missing = []
        for name, doc in zip(names, docs, strict=True):
            if doc is None:
                missing.append(name)
                continue
            try:
                self.records[name] = SynsetRecord.from_doc(doc)
            except (KeyError, ValueError, TypeError):
                log.warning("ignoring a malformed ontology document %r", name)
                missing.append(name)
        if missing:
            built: list[SynsetRecord] = await self.run_wordnet(
                _build_records, self.wordnet, missing
            )
            for record in built:
                if record.name not in self.records:
                    self.records[record.name] = record
                    self._queue_record(record)

    async def _stored_ids(self, ids: list[str]) -> set[str]:
        """Which of ``ids`` the ontology collection holds (one ``$in`` query: a scan on
        FerretDB, so once per chunk, never per record).

        Raises:
            OntologyStoreError: the query failed (the chunk stays pending).
        """
        assert self.db is not None
        try:
            cursor = self.db[ONTOLOGY].find({"_id": {"$in": ids}}, {"_id": 1})
            return {str(d["_id"]) async for d in cursor}
        except mongo_errors.PyMongoError as exc:
            raise OntologyStoreError(f"ontology read failed: {exc}") from exc

    async def _find_one(self, collection: str, doc_id: str) -> dict[str, Any] | None:
        if self.db is None or (collection, doc_id) in self._missing:
            return None
        async with self._read_slots:
            self.db_reads += 1
            try:
                doc = await self.db[collection].find_one({"_id": doc_id})
            except mongo_errors.PyMongoError as exc:
                # The ontology can always be rebuilt from WordNet: degrade, do not fail.
                log.warning("ontology read of %r failed (%s); using WordNet", doc_id, exc)
                return None
        if doc is None:
            self._missing.add((collection, doc_id))
        return doc

    # -- writes (behind) ---------------------------------------------------------------------

    def _queue_record(self, record: SynsetRecord, *, check: bool = False) -> None:
        """``check``: the record may be stored already (taken from the lexicon without a
        read); the writer asks MongoDB which of a chunk are, in one query."""
        if self.db is None:
            return
        self._pending_records[record.name] = record.to_doc()
        if check:
            self._unchecked.add(record.name)
        self._kick()

    def _queue_word(self, entry: WordEntry) -> None:
        if self.db is None:
            return
        self._pending_words[entry.doc_id] = entry.to_doc()
        self._kick()

    def _kick(self) -> None:
        self._idle.clear()
        self._wake.set()

    async def flush(self) -> None:
        """Wait until every record and word found so far is written to MongoDB."""
        if self.db is None:
            return
        if self._writer is None:
            await self._write_pending()
            return
        await self._idle.wait()

    async def _write_loop(self) -> None:
        delay = 0.1
        while True:
            await self._wake.wait()
            self._wake.clear()
            try:
                await self._write_pending()
                delay = 0.1
            except OntologyStoreError as exc:
                log.warning("%s; retrying in %.1fs", exc, delay)
                await asyncio.sleep(delay)
                delay = min(delay * 2, 5.0)
                self._wake.set()
                continue
            if not self._pending_records and not self._pending_words:
                self._idle.set()

    async def _write_pending(self) -> None:
        """Raises: OntologyStoreError when a chunk fails (it stays pending)."""
        assert self.db is not None
        # Records first: a word document is written only once the records it names are.
        # What was looked up and absent is new, so it is inserted: FerretDB inserts fast,
        # while an upsert of a new _id scans the collection. Records taken from the lexicon
        # were not looked up: one $in query per chunk tells which are stored already. A
        # duplicate key means another process wrote the same WordNet-derived document.
        for collection, pending in (
            (ONTOLOGY, self._pending_records),
            (WORDS, self._pending_words),
        ):
            while pending:
                ids = list(pending)[:INSERT_CHUNK]
                docs = [pending[i] for i in ids]
                if collection == ONTOLOGY and self._unchecked.intersection(ids):
                    stored = await self._stored_ids(ids)
                    self._unchecked.difference_update(ids)
                    for i in stored:
                        if pending.get(i) is not None:
                            del pending[i]
                    docs = [d for i, d in zip(ids, docs, strict=True) if i not in stored]
                    ids = [i for i in ids if i not in stored]
                    if not docs:
                        continue
                try:
                    await self.db[collection].insert_many(docs, ordered=False)
                except mongo_errors.BulkWriteError as exc:
                    errors = exc.details.get("writeErrors", [])
                    if any(e.get("code") != _DUPLICATE_KEY for e in errors):
                        raise OntologyStoreError(f"ontology write failed: {exc}") from exc
                except mongo_errors.PyMongoError as exc:
                    raise OntologyStoreError(f"ontology write failed: {exc}") from exc
                for i, d in zip(ids, docs, strict=True):
                    if pending.get(i) is d:
                        del pending[i]
                    self._missing.discard((collection, i))


def _entry_synsets(entry: WordEntry) -> list[str]:
    names = list(entry.senses)
    for level in entry.backoff:
        names.extend(level)
    names.extend(entry.compounds)
    names.extend(e.synset for e in entry.affords)
    return names


def _build_records(wordnet: WordNet, names: list[str]) -> list[SynsetRecord]:
    """Records of ``names`` and of all their ancestors (on the WordNet thread).

    Raises:
        KeyError: a name is not a synset.
    """
    out: dict[str, SynsetRecord] = {}
    for name in names:
        record = wordnet.record(name)
        out[name] = record
        for path in record.paths:
            for node in path:
                if node not in out:
                    out[node] = wordnet.record(node)
    return list(out.values())

"""AnchorStore: the MongoDB anchor space, shared by any number of server processes.

An :class:`AnchorStore` is the :class:`~anchoring.store.working_set.WorkingSet` of one
process over the commit log in MongoDB (:mod:`anchoring.store.mongo_log`): :meth:`open`
loads the anchor space (the legacy ``anchors`` snapshot and ``anchor_journal`` of earlier
versions, read-only, then every commit of ``anchor_log``) and starts a follower that applies
the commits of the other processes as they appear — by a change stream where the database
has them (a replica set), otherwise by looking up the next sequence number every
``follow_poll_s``. Compaction deletes, in the background, commits whose every anchor has
been written again since (after ``retention_s``, so that followers have read them).

Only what MongoDB 4.4+ and FerretDB v1 both serve correctly is used (DESIGN.md "MongoDB"):
inserts (each commit is one), finds by string ``_id``, full scans at start, ``delete_many``
with ``$in`` in the background.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
import warnings
from dataclasses import dataclass
from typing import Any, Final, Self

from anchoring.errors import (
    AnchorNotFoundError,
    InvalidAnchorError,
    StoreError,
    StoreUnavailableError,
)
from anchoring.model import Anchor
from anchoring.store.codec import decode_anchor
from anchoring.store.driver import call
from anchoring.store.index import AnchorIndex
from anchoring.store.journal import JOURNAL, JournalOp, replay
from anchoring.store.log import Commit, OpKind
from anchoring.store.log_codec import CommitDecoder
from anchoring.store.mongo_log import (
    BLOCKS,
    HEADS,
    LOG,
    META,
    RECENT,
    SLOTS,
    MongoLog,
)
from anchoring.store.working_set import WorkingSet

with warnings.catch_warnings():
    # pymongo's optional OCSP support imports an old cryptography API at import time.
    warnings.simplefilter("ignore")
    import pymongo
    from pymongo import AsyncMongoClient
    from pymongo import errors as mongo_errors
    from pymongo.asynchronous.database import AsyncDatabase

log = logging.getLogger(__name__)

ANCHORS: Final = "anchors"  # legacy snapshot (read at start, never written)
COUNTERS: Final = "symbol_counters"  # legacy symbol counters (read at start)
IDLE_AFTER_S: Final = 2.0  # no commit of another process for this long: poll less often
IDLE_POLLS: Final = 5  # at most this many poll intervals between polls when idle
PROBE_EVERY_S: Final = 1.0  # how often an idle follower also looks in the log itself ...
PROBE_MAX_S: Final = 8.0  # ... at first: each probe that finds nothing doubles the wait


@dataclass(frozen=True, slots=True)
class StoreConfig:
    """Settings of an :class:`AnchorStore`.

    Attributes:
        uri: MongoDB connection string (``mongodb://host:port/``).
        database: name of the anchor-space database.
        timeout_s: timeout of every database call (pymongo ``timeoutMS``).
        write_deadline_s: how long a commit keeps retrying while the database is down.
        history_limit: volatile-history entries kept per anchor.
        insert_batch: anchors per commit of :meth:`AnchorStore.import_anchors`.
        compact_after: superseded commits that trigger a background compaction.
        retention_s: superseded commits are kept at least this long (followers read them).
        follow_poll_s: how often the follower looks for other processes' commits when
            the database has no change streams; 0 turns following off.
        origin: this process's name in the log (default: host, pid and a random part).
    """

    uri: str
    database: str = "anchor_space"
    timeout_s: float = 5.0
    write_deadline_s: float = 10.0
    history_limit: int = 64
    insert_batch: int = 250
    compact_after: int = 300
    retention_s: float = 10.0
    follow_poll_s: float = 0.02
    origin: str | None = None


class AnchorStore(WorkingSet):
    """The anchor space in MongoDB (module docs); ``async with AnchorStore(config) as s:``."""

    def __init__(self, config: StoreConfig) -> None:
        self.config = config
        self._client: AsyncMongoClient[dict[str, Any]] | None = None
        self._mongo_log: MongoLog | None = None
        # Commits are read on top of the working set as it is when they are applied.
        self._decoder = CommitDecoder(self._current, config.history_limit)
        super().__init__(_ClosedLog(), history_limit=config.history_limit, origin=config.origin)
        # symbol (or lease, frame) → the commits its state is read from: its newest keyframe
        # and the deltas after it (log_codec module docs)
        self._latest: dict[str, list[int]] = {}
        self._live: dict[int, int] = {}  # commit → how many of its ops are current
        self._keep: set[int] = set()  # commits with deletes: never superseded
        self._garbage: list[tuple[int, float]] = []  # (commit, when it became garbage)
        self._compaction: asyncio.Task[int] | None = None
        self._follower: asyncio.Task[None] | None = None
        self.following = ""  # "change stream", "polling" or "" (not following)
        self._closing = False
        self.loaded_at: float | None = None

    def _current(self, symbol: str) -> Anchor | None:
        return self.index.get(symbol)  # self.index is replaced when the space is reloaded

    # -- lifecycle -----------------------------------------------------------------------

    async def open(self) -> Self:
        """Connect, create the indexes, load the anchor space and start following.

        Raises:
            StoreUnavailableError: the database cannot be reached within the timeout.
            StoreError: the database refused to create the indexes or serve the scan.
        """
        timeout_ms = int(self.config.timeout_s * 1000)
        self._client = AsyncMongoClient(
            self.config.uri,
            tz_aware=True,
            timeoutMS=timeout_ms,
            serverSelectionTimeoutMS=timeout_ms,
            connectTimeoutMS=timeout_ms,
            appname="semantic-anchor-server",
        )
        self._mongo_log = MongoLog(
            self.db, self.origin, self._decoder, write_deadline_s=self.config.write_deadline_s
        )
        self.log = self._mongo_log
        self.commit_deadline_s = max(30.0, 3 * self.config.write_deadline_s)
        await call(self._ensure_indexes)
        await self._load()
        self.loaded_at = time.time()
        self._closing = False
        if self.config.follow_poll_s > 0:
            self._follower = asyncio.create_task(self._follow(), name="anchor-log-follower")
        return self

    async def close(self) -> None:
        self._closing = True
        if self._follower is not None:
            # The driver can swallow a cancellation in a call; the flag ends the loop then.
            self._follower.cancel()
            await asyncio.wait([self._follower], timeout=5.0)
            self._follower = None
        if self._compaction is not None and not self._compaction.done():
            with contextlib.suppress(Exception):
                await asyncio.wait_for(asyncio.shield(self._compaction), 10.0)
        if self._client is not None:
            await self._client.close()
            self._client = None

    async def __aenter__(self) -> Self:
        return await self.open()

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    @property
    def db(self) -> AsyncDatabase[dict[str, Any]]:
        """The anchor-space database (other packages keep their collections here).

        Raises:
            StoreError: the store is not open.
        """
        if self._client is None:
            raise StoreError("the anchor store is not open")
        return self._client[self.config.database]

    async def ping(self) -> float:
        """Round-trip a ``ping`` and return its latency in seconds.

        Raises:
            StoreUnavailableError: the database does not answer.
        """
        start = time.perf_counter()
        await call(lambda: self.db.command("ping"))
        return time.perf_counter() - start

    async def drop(self) -> None:
        """Delete the whole anchor space (every collection of the store) and start empty.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        for name in (LOG, SLOTS, HEADS, RECENT, META, BLOCKS, ANCHORS, JOURNAL, COUNTERS):
            await call(lambda name=name: self.db.drop_collection(name))  # type: ignore[misc]
        await call(self._ensure_indexes)
        await self._load()

    async def _ensure_indexes(self) -> None:
        await self.db[LOG].create_index([("symbols", pymongo.ASCENDING)], name="symbols")

    async def _load(self) -> None:
        """The legacy snapshot and journal (read-only), then every commit of the log."""
        db = self.db
        snapshots = await call(lambda: db[ANCHORS].find({}, batch_size=2000).to_list(None))
        journal = await call(lambda: db[JOURNAL].find({}, batch_size=2000).to_list(None))
        legacy = replay(snapshots, journal)
        index = AnchorIndex()
        index.put_many(legacy.anchors)
        for old, keeper in legacy.aliases.items():
            index.remove(old, merged_into=index.resolve(keeper))
        counters = await call(lambda: db[COUNTERS].find({}).to_list(None))
        for doc in counters:
            category = str(doc["_id"])
            legacy.numbers[category] = max(legacy.numbers.get(category, 0), int(doc.get("n", 0)))
        self.index, self._revs, self._numbers = index, dict(legacy.revs), dict(legacy.numbers)
        self.revision = 0
        assert self._mongo_log is not None
        commits = await self._mongo_log.read_all()
        with index.bulk():  # one sort at the end, not an insertion per anchor and field
            for commit in commits:
                self._apply(commit)
        # What a process that stopped left as garbage is this one's to compact.
        self._garbage = [(seq, 0.0) for seq, live in self._live.items() if live == 0]
        self._garbage = [g for g in self._garbage if g[0] not in self._keep]
        log.info(
            "loaded %d anchors (%d legacy documents, %d commits, revision %d)",
            len(index),
            len(snapshots) + len(journal),
            len(commits),
            self.revision,
        )

    # -- following the other processes ---------------------------------------------------

    async def _follow(self) -> None:
        """Apply other processes' commits as they appear, for as long as the store is open."""
        if await self._follow_change_stream():
            return
        self.following = "polling"
        assert self._mongo_log is not None
        mongo_log = self._mongo_log
        delay = self.config.follow_poll_s
        last_ok = last_commit = last_probe = time.monotonic()
        last_warned = 0.0
        known_head = 0
        probe_every = PROBE_EVERY_S
        while self._following():
            try:
                head, docs = await mongo_log.read_recent(self.revision)
                now = time.monotonic()
                applied = 0
                if head != known_head:
                    known_head, last_commit, probe_every = head, now, PROBE_EVERY_S
                if head > self.revision:
                    applied = await self._apply_recent(docs, head)
                    if not applied and head > self.revision:  # neither copied nor in the log
                        await self._resync()
                elif now - last_commit > probe_every and now - last_probe > probe_every:
                    # A writer that died between its commit and publishing it leaves it
                    # only in the log, until another commit follows it; when the heads
                    # stand still, look there now and then. Every read of the log costs
                    # FerretDB a scan of it (mongo_log module docs): never while they move.
                    last_probe = now
                    if now - last_ok > self.config.retention_s / 2:
                        await self._resync()  # may have missed compacted commits while away
                    applied = await self._apply_recent([], None)
                    probe_every = min(probe_every * 2, PROBE_MAX_S) if not applied else probe_every
                last_ok = now
            except StoreUnavailableError as exc:
                if time.monotonic() - last_warned > 10.0:  # not at every retry
                    last_warned = time.monotonic()
                    log.warning("cannot follow the anchor log (%s); retrying", exc)
                await asyncio.sleep(1.0)
                continue
            except InvalidAnchorError as exc:
                log.error("cannot read commit %d: %s", self.revision + 1, exc)
                await asyncio.sleep(1.0)
                continue
            except StoreError as exc:  # the client was closed under the follower
                if not self._following():
                    return
                log.error("cannot follow the anchor log: %s", exc)
                await asyncio.sleep(1.0)
                continue
            if applied:
                last_commit = time.monotonic()
                delay = self.config.follow_poll_s
                continue
            await asyncio.sleep(delay)
            if time.monotonic() - last_commit > IDLE_AFTER_S:
                # Nothing for a while: poll less often, up to IDLE_POLLS times slower.
                delay = min(delay * 1.25, self.config.follow_poll_s * IDLE_POLLS)

    async def _apply_recent(self, docs: list[dict[str, Any]], head: int | None) -> int:
        """Apply the followers' copies of new commits in order, up to ``head`` (``None``:
        as far as the log goes); a commit missing there is read from the log. Returns how
        many commits were applied."""
        assert self._mongo_log is not None
        by_seq = {int(d["seq"]): d for d in docs if "seq" in d}
        applied = 0
        async with self._lock:
            while head is None or self.revision < head:
                seq = self.revision + 1
                doc = by_seq.get(seq) or await self._mongo_log.read_doc(seq)
                if doc is None:
                    return applied
                commit = self._mongo_log.decoder.decode(doc)
                if self.receive(commit):
                    applied += 1
            return applied

    def _following(self) -> bool:
        return not self._closing

    async def _follow_change_stream(self) -> bool:
        """Follow through a change stream; ``False`` at once when the database has none."""
        try:
            stream = await self.db[LOG].watch([{"$match": {"operationType": "insert"}}])
        except mongo_errors.PyMongoError as exc:
            log.info("no change streams (%s): following the anchor log by polling", exc)
            return False
        self.following = "change stream"
        async with stream:
            await self.catch_up()  # what was committed before the stream opened
            async for change in stream:
                async with self._lock:
                    try:
                        doc = change["fullDocument"]
                        if int(doc["seq"]) > self.revision + 1:
                            await self._catch_up()
                        # Decoded on the state it follows: its deltas need that.
                        commit = self._decoder.decode(doc)
                    except (InvalidAnchorError, KeyError, TypeError, ValueError) as exc:
                        log.error("cannot read a commit of the change stream: %s", exc)
                        continue
                    self.receive(commit)
        return True

    async def _resync(self) -> None:
        """Catch up with one scan when commits the follower has not read were compacted."""
        assert self._mongo_log is not None
        if await self._mongo_log.compacted() <= self.revision:
            return
        commits = await self._mongo_log.read_all(after=self.revision)
        async with self._lock:
            for commit in commits:
                if commit.seq > self.revision:
                    self.revision = commit.seq - 1  # the gap was superseded commits
                    self.receive(commit)

    # -- compaction ----------------------------------------------------------------------

    def _applied(self, commit: Commit) -> None:
        # A commit is garbage once everything it holds was written again later: each
        # anchor it wrote, and the lease and the newest frame stamp of its partition
        # (which the working set rebuilds from the log at start).
        # A delta needs the commits before it back to its anchor's keyframe.
        keys = [(op.symbol, op.is_delta) for op in commit.ops]
        if commit.lease is not None:
            keys.append((f"\x00lease/{commit.lease.partition}", False))
        if commit.partition and commit.frame is not None:
            keys.append((f"\x00frame/{commit.partition}", False))
        now = time.time()
        # What a commit supersedes is its writer's to delete: one process compacts each
        # commit (a compaction costs FerretDB a scan of the log).
        ours = commit.origin == self.origin
        for key, delta in keys:
            chain = self._latest.setdefault(key, [])
            if delta:
                chain.append(commit.seq)
                continue
            for previous in chain:
                if previous in self._live:
                    self._live[previous] -= 1
                    if self._live[previous] == 0 and previous not in self._keep and ours:
                        self._garbage.append((previous, now))
            chain[:] = [commit.seq]
        if any(op.kind is OpKind.DELETE for op in commit.ops):
            self._keep.add(commit.seq)  # a deletion is never written again
        self._live[commit.seq] = len(keys)
        if not keys and commit.seq not in self._keep and ours:
            self._garbage.append((commit.seq, now))
        if self._mongo_log is not None:
            self._maybe_compact()

    def _maybe_compact(self) -> None:
        running = self._compaction is not None and not self._compaction.done()
        enough = len(self._garbage) >= self.config.compact_after
        # Garbage is kept in the order it became garbage: when the compact_after-th is past
        # the retention, so are those before it. Compacting fewer at a time would scan the
        # whole log for each (FerretDB: mongo_log module docs).
        if (
            enough
            and not running
            and self._garbage[self.config.compact_after - 1][1]
            <= (time.time() - self.config.retention_s)
        ):
            with contextlib.suppress(RuntimeError):  # no running loop (closing)
                task = asyncio.get_running_loop().create_task(self.compact())
                task.add_done_callback(_report_compaction)
                self._compaction = task

    async def compact(self, *, retention_s: float | None = None) -> int:
        """Delete superseded commits older than the retention; return how many.

        Raises:
            StoreUnavailableError: the database is unreachable (what was not deleted is
                kept for the next compaction).
        """
        assert self._mongo_log is not None
        retention = self.config.retention_s if retention_s is None else retention_s
        horizon = time.time() - retention
        due = [seq for seq, when in self._garbage if when <= horizon]
        if not due:
            return 0
        chosen = set(due)
        self._garbage = [g for g in self._garbage if g[0] not in chosen]
        try:
            deleted = await self._mongo_log.delete(sorted(due), below=max(due))
        except StoreError:
            self._garbage.extend((seq, 0.0) for seq in due)
            raise
        for seq in due:
            self._live.pop(seq, None)
        log.info("compacted the anchor log: %d commits deleted", deleted)
        return deleted

    # -- reads that must hit the database ------------------------------------------------

    async def fetch(self, symbol: str) -> Anchor:
        """Read an anchor from MongoDB (bypassing the working set), following merges.

        Raises:
            AnchorNotFoundError: no live anchor has this symbol.
            StoreUnavailableError: the database is unreachable.
        """
        docs = await call(lambda: self.db[LOG].find({"symbols": symbol}).to_list(None))
        if docs:
            # Its newest keyframe and the deltas after it, replayed on nothing.
            commits = CommitDecoder(lambda _: None, self.history_limit).decode_run(docs)
            ops = [o for c in commits for o in c.ops if o.symbol == symbol]
            if not ops:
                raise AnchorNotFoundError(symbol)
            op = ops[-1]
            if op.kind is OpKind.DELETE:
                if op.merged_into:
                    return await self.fetch(op.merged_into)
                raise AnchorNotFoundError(symbol)
            assert op.anchor is not None
            return op.anchor
        entries = await call(lambda: self.db[JOURNAL].find({"symbol": symbol}).to_list(None))
        if entries:
            entry = max(entries, key=lambda e: e["_id"])
            if entry.get("op") == JournalOp.DELETE:
                if entry.get("merged_into"):
                    return await self.fetch(str(entry["merged_into"]))
                raise AnchorNotFoundError(symbol)
            return decode_anchor(entry["doc"])
        doc = await call(lambda: self.db[ANCHORS].find_one({"_id": symbol}))
        if doc is None:
            raise AnchorNotFoundError(symbol)
        return decode_anchor(doc)


def _report_compaction(task: asyncio.Task[int]) -> None:
    if not task.cancelled() and (exc := task.exception()) is not None:
        # Nothing is lost: what was not deleted waits for the next compaction.
        log.warning("anchor log compaction failed, retried later: %s", exc)


class _ClosedLog:
    """The log of a store that is not open: every use says so."""

    class _Symbols:
        async def allocate(self, category: str, count: int, floor: int) -> list[int]:
            raise StoreError("the anchor store is not open")

    symbols = _Symbols()

    async def append(self, commit: Commit) -> None:
        raise StoreError("the anchor store is not open")

    async def read_run(self, first: int, count: int) -> list[Commit]:
        raise StoreError("the anchor store is not open")

"""The commit log in MongoDB: the ``anchor_log`` collection, symbol blocks, the follower.

Layout (what was measured on FerretDB v1.24.2 / SQLite decides it). FerretDB answers every
read, even an equality on ``_id``, by parsing each row of the collection (its SQLite
pushdown is ``json_each`` over the row, which no index serves: ~0.25 ms per 100 KB row), so
what is read often lives in small collections, and the log is kept small (packed deltas,
:mod:`anchoring.store.log_codec`; compaction).

* ``anchor_log`` — one document per commit, ``_id`` = the sequence number as a zero-padded
  string (``"000000000042"``); layout in :mod:`anchoring.store.log_codec`.
* ``anchor_log_slots`` — the newest 8 commits, each in slot ``seq % 8`` (``_id: "slot-3"``),
  and ``anchor_log_heads`` — ``{_id: <process>, seq}``, the newest commit each process has
  published. Followers poll the heads (a few tiny documents), and read a slot only when a
  head is past them. A commit missing there (its slot reused, or its writer died before
  publishing it) is read from the log.
* ``symbol_blocks`` — ``{_id: "cup/5", holder, t}``: the process that inserted it owns the
  number 5 of ``cup``. An insert of an existing ``_id`` fails atomically on MongoDB and
  FerretDB alike (``findAndModify`` with ``$inc`` does not: measured, 300 concurrent
  increments from 3 clients gave 103 distinct values), so symbols never collide.
* ``anchor_log_meta`` — ``{_id: "compacted", seq}``: commits up to ``seq`` may have been
  deleted by compaction (they were superseded); a follower behind it re-reads with a scan.

A commit that cannot be acknowledged is retried until ``write_deadline_s``; on a retry a
duplicate ``_id`` is compared with the commit's own id (``cid``), so a lost acknowledgement
is never mistaken for a lost race, nor the other way round.
"""

from __future__ import annotations

import asyncio
import logging
import time
import uuid
import warnings
from collections.abc import Sequence
from typing import Any, Final

from anchoring.errors import (
    StoreUnavailableError,
    StoreWriteError,
)
from anchoring.store.codec import to_datetime
from anchoring.store.driver import DUPLICATE_KEY, TRANSIENT, call
from anchoring.store.log import Commit, SequenceTakenError
from anchoring.store.log_codec import CommitDecoder, encode_commit, log_key

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import pymongo
    from pymongo import errors as mongo_errors
    from pymongo.asynchronous.database import AsyncDatabase

log = logging.getLogger(__name__)

LOG: Final = "anchor_log"
BLOCKS: Final = "symbol_blocks"
META: Final = "anchor_log_meta"
SLOTS: Final = "anchor_log_slots"
HEADS: Final = "anchor_log_heads"
RECENT: Final = "anchor_log_recent"  # the followers' copies before slots (dropped with a space)
SLOT_COUNT: Final = 8  # commits kept in SLOTS, one document each
COMPACTION_TIMEOUT_S: Final = 60.0


def slot_key(seq: int) -> str:
    """The ``_id`` of the slot that holds the followers' copy of commit ``seq``."""
    return f"slot-{seq % SLOT_COUNT}"


class MongoSymbols:
    """Symbol numbers claimed one by one in ``symbol_blocks`` (module docs).

    A claim is an insert of ``{_id: "cup/5"}``; numbers another process claimed first are
    skipped, so numbering stays dense (``cup-4``, ``cup-5``) and no number is handed out
    twice, even by processes that die between claiming and committing.
    """

    def __init__(self, db: AsyncDatabase[dict[str, Any]], holder: str) -> None:
        self.db = db
        self.holder = holder

    async def allocate(self, category: str, count: int, floor: int) -> list[int]:
        out: list[int] = []
        candidate = floor
        while len(out) < count:
            wanted = list(range(candidate + 1, candidate + 1 + count - len(out)))
            candidate = wanted[-1]
            refused = await self._claim(category, wanted)
            out.extend(n for i, n in enumerate(wanted) if i not in refused)
        return out

    async def _claim(self, category: str, numbers: list[int]) -> set[int]:
        """Insert the claims; return the indexes of ``numbers`` others hold already."""
        now = time.time()
        docs = [{"_id": f"{category}/{n}", "holder": self.holder, "t": now} for n in numbers]
        try:
            await self.db[BLOCKS].insert_many(docs, ordered=False)
        except mongo_errors.BulkWriteError as exc:
            errors = exc.details.get("writeErrors", [])
            if any(e.get("code") != DUPLICATE_KEY for e in errors) or not errors:
                raise StoreWriteError(f"the anchor database refused a claim: {exc}") from exc
            return {int(e["index"]) for e in errors}
        except TRANSIENT as exc:
            raise StoreUnavailableError(f"the anchor database is unreachable: {exc}") from exc
        except mongo_errors.PyMongoError as exc:
            raise StoreWriteError(f"the anchor database refused a claim: {exc}") from exc
        return set()


class MongoLog:
    """The commit log of one anchor-space database.

    Args:
        db: the anchor-space database.
        holder: this process's name (owner of the symbol blocks it claims).
        decoder: reads commits on top of the reader's anchors (deltas need them).
        write_deadline_s: how long an append keeps retrying while the database is down.
    """

    def __init__(
        self,
        db: AsyncDatabase[dict[str, Any]],
        holder: str,
        decoder: CommitDecoder,
        *,
        write_deadline_s: float = 10.0,
    ) -> None:
        self.db = db
        self.symbols = MongoSymbols(db, holder)
        self.decoder = decoder
        self.write_deadline_s = write_deadline_s

    @property
    def _log(self) -> Any:
        return self.db[LOG]

    async def append(self, commit: Commit) -> None:
        cid = uuid.uuid4().hex
        doc = encode_commit(commit, cid)
        deadline = time.monotonic() + self.write_deadline_s
        delay = 0.05
        attempt = 0
        while True:
            attempt += 1
            try:
                await self._log.insert_one(doc)
                await self._publish(commit, doc)
                return
            except mongo_errors.DuplicateKeyError as exc:
                if attempt > 1 and await self._is_ours(commit.seq, cid):
                    await self._publish(commit, doc)
                    return  # the earlier attempt went in; its acknowledgement was lost
                raise SequenceTakenError(f"commit {commit.seq} exists") from exc
            except TRANSIENT as exc:
                if time.monotonic() + delay > deadline:
                    raise StoreUnavailableError(
                        f"the anchor database is unreachable: {exc}"
                    ) from exc
                log.warning("anchor database unreachable (%s); retrying in %.2fs", exc, delay)
            except mongo_errors.PyMongoError as exc:
                raise StoreWriteError(f"the anchor database refused a commit: {exc}") from exc
            await asyncio.sleep(delay)
            delay = min(delay * 2, 1.0)

    async def _publish(self, commit: Commit, log_doc: dict[str, Any]) -> None:
        """Copy a durable commit into its slot for the followers, then raise this process's
        head (best effort: a follower that misses the copy reads the commit from the log).

        Followers poll the heads, a few tiny documents, and read a slot only when a head is
        past them: both by primary key, the only read FerretDB does not answer with a scan
        (module docs). The copy goes first, so a follower that sees a head finds its slot.
        """
        try:
            copy = {**log_doc, "_id": slot_key(commit.seq)}
            await self.db[SLOTS].replace_one({"_id": copy["_id"]}, copy, upsert=True)
            await self.db[HEADS].update_one(
                {"_id": commit.origin or "-"},
                {"$max": {"seq": commit.seq}, "$set": {"t": to_datetime(commit.t)}},
                upsert=True,
            )
        except mongo_errors.PyMongoError as exc:
            log.warning("commit %d not copied for the followers: %s", commit.seq, exc)

    async def head(self) -> int:
        """The newest commit that a process has published (0 when none has).

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        heads = await call(lambda: self.db[HEADS].find({}, {"seq": 1}).to_list(None))
        return max((int(h.get("seq", 0)) for h in heads), default=0)

    async def read_recent(self, after: int) -> tuple[int, list[dict[str, Any]]]:
        """The newest published commit, and the followers' copies of the commits after
        ``after`` that are still in their slots, in order. A commit in between whose slot
        was reused is left out: read it from the log.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        head = await self.head()
        wanted = range(max(after + 1, head - SLOT_COUNT + 1), head + 1)
        # One primary-key lookup per slot, at once: a follower behind by k commits waits
        # one round trip, not k (an $in query would make FerretDB scan the slots).
        found = await asyncio.gather(*(self._slot(seq) for seq in wanted))
        docs = [
            d for n, d in zip(wanted, found, strict=True) if d is not None and d.get("seq") == n
        ]
        return head, docs

    async def _slot(self, seq: int) -> dict[str, Any] | None:
        slot = slot_key(seq)
        doc: dict[str, Any] | None = await call(lambda: self.db[SLOTS].find_one({"_id": slot}))
        return doc

    async def _is_ours(self, seq: int, cid: str) -> bool:
        doc = await call(lambda: self._log.find_one({"_id": log_key(seq)}, {"cid": 1}))
        return doc is not None and doc.get("cid") == cid

    async def read_doc(self, seq: int) -> dict[str, Any] | None:
        """The document of commit ``seq`` (``None``: not written, or compacted).

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        doc: dict[str, Any] | None = await call(lambda: self._log.find_one({"_id": log_key(seq)}))
        return doc

    async def read_run(self, first: int, count: int) -> list[Commit]:
        """The commits ``first .. first + count - 1`` up to the first missing one, with one
        range query (a follower that fell behind catches up at the database's throughput,
        not at one round trip per commit; on FerretDB, any read is a scan).

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        query = {"_id": {"$gte": log_key(first), "$lt": log_key(first + count)}}
        docs = await call(lambda: self._log.find(query).to_list(None))
        out: list[Commit] = []
        for commit in self.decoder.decode_run(docs):
            if commit.seq != first + len(out):
                break
            out.append(commit)
        return out

    async def read_all(self, after: int = 0) -> list[Commit]:
        """Every commit after ``after`` in order, with one scan (start, or a follower that
        fell behind a compaction). Damaged entries are skipped with a warning.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        query = {"_id": {"$gt": log_key(after)}} if after else {}
        # A seeding commit of 250 anchors is a document of about 600 kB: a batch of 500 of
        # them (298 MB) is past the 48 MB a reply may have, so the load failed at 100k.
        docs = await call(lambda: self._log.find(query, batch_size=16).to_list(None))
        return self.decoder.decode_run(docs)

    async def compacted(self) -> int:
        """Commits up to this number may have been deleted by compaction.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        doc = await call(lambda: self.db[META].find_one({"_id": "compacted"}))
        return int(doc["seq"]) if doc else 0

    async def delete(self, seqs: Sequence[int], *, below: int) -> int:
        """Delete superseded commits (one scan per thousand), raise the compaction mark, and
        drop the heads behind the newest.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        deleted = 0
        for start in range(0, len(seqs), 1000):
            keys = [log_key(s) for s in seqs[start : start + 1000]]
            # In the background, and FerretDB scans the whole log for it: more time.
            with pymongo.timeout(COMPACTION_TIMEOUT_S):
                result = await call(
                    lambda keys=keys: self._log.delete_many({"_id": {"$in": keys}})  # type: ignore[misc]
                )
            deleted += int(result.deleted_count)
        if seqs:
            mark = {"_id": "compacted", "seq": below}
            current = await self.compacted()
            if below > current:
                await call(
                    lambda: self.db[META].replace_one({"_id": "compacted"}, mark, upsert=True)
                )
            # Followers use only the newest head; every process that ever wrote left one, and
            # each poll reads them all. Those behind the newest can go (a writer's next
            # publish recreates its own).
            newest = await self.head()
            await call(lambda: self.db[HEADS].delete_many({"seq": {"$lt": newest}}))
        return deleted

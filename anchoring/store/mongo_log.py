"""The commit log in MongoDB: the ``anchor_log`` collection, symbol blocks, the follower.

Layout (what was measured on FerretDB v1.24.2 / SQLite decides it):

* ``anchor_log`` — one document per commit, ``_id`` = the sequence number as a zero-padded
  string (``"000000000042"``): FerretDB answers an equality lookup on a *string* ``_id``
  from its primary key (~1-10 ms), but scans the collection for an integer ``_id`` or any
  range (0.3 ms a document). So following the log is one primary-key lookup of the next
  number, never a query. A commit document::

      {_id: "000000000042", seq: 42, cid: "<commit id>", t: Date, origin: "host:pid:x",
       partition?: "kitchen", frame?: 1700000000.5,
       lease?: {partition, holder, epoch, expires: Date},
       symbols: ["cup-4", ...],                         # multikey index: fetch by symbol
       ops: [{s: "cup-4", k: "create" | "put" | "delete", rev: 3,
              doc?: <anchor document (codec)>, into?: "cup-1"}, ...]}

* ``symbol_blocks`` — ``{_id: "cup/5", holder, t}``: the process that inserted it owns the
  number 5 of ``cup``. An insert of an existing ``_id`` fails atomically on MongoDB and
  FerretDB alike (``findAndModify`` with ``$inc`` does not: measured, 300 concurrent
  increments from 3 clients gave 103 distinct values), so symbols never collide.
* ``anchor_log_recent`` — a copy of the newest 6-8 commits for the followers, where a put
  that appended observations carries only those (``tail``) instead of the whole history:
  FerretDB scans a collection on every read, even by ``_id`` (measured: 600 ms at 200 frame
  commits in ``anchor_log``), so followers read this small one with one query a poll. A
  commit missing there, or that does not fit the follower's state, is read from the log.
* ``anchor_log_meta`` — ``{_id: "compacted", seq}``: commits up to ``seq`` may have been
  deleted by compaction (they were superseded); a follower behind it re-reads with a scan.

A commit that cannot be acknowledged is retried until ``write_deadline_s``; on a retry a
duplicate ``_id`` is compared with the commit's own id (``cid``), so a lost acknowledgement
is never mistaken for a lost race, nor the other way round.
"""

from __future__ import annotations

import asyncio
import dataclasses
import logging
import time
import uuid
import warnings
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Final

from anchoring.errors import (
    InvalidAnchorError,
    StoreUnavailableError,
    StoreWriteError,
)
from anchoring.model import Anchor
from anchoring.store.codec import (
    decode_anchor,
    decode_observation,
    encode_anchor,
    from_datetime,
    to_datetime,
)
from anchoring.store.driver import DUPLICATE_KEY, TRANSIENT, call
from anchoring.store.log import Commit, Lease, Op, OpKind, SequenceTakenError

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from pymongo import errors as mongo_errors
    from pymongo.asynchronous.database import AsyncDatabase

log = logging.getLogger(__name__)

LOG: Final = "anchor_log"
BLOCKS: Final = "symbol_blocks"
META: Final = "anchor_log_meta"
RECENT: Final = "anchor_log_recent"
RECENT_KEEP: Final = 6  # commits kept in RECENT (FerretDB scans it on every read: ~0.2 ms a KB)
RECENT_TRIM_EVERY: Final = 2  # commits between two trims of RECENT


def log_key(seq: int) -> str:
    """The ``_id`` of commit ``seq``."""
    return f"{seq:012d}"


def encode_commit(commit: Commit, cid: str) -> dict[str, Any]:
    ops = []
    for op in commit.ops:
        entry: dict[str, Any] = {"s": op.symbol, "k": op.kind.value, "rev": op.rev}
        if op.anchor is not None:
            entry["doc"] = encode_anchor(op.anchor, rev=op.rev, updated=commit.t)
        if op.merged_into:
            entry["into"] = op.merged_into
        ops.append(entry)
    doc: dict[str, Any] = {
        "_id": log_key(commit.seq),
        "seq": commit.seq,
        "cid": cid,
        "t": to_datetime(commit.t),
        "origin": commit.origin,
        "symbols": [op.symbol for op in commit.ops],
        "ops": ops,
    }
    if commit.partition:
        doc["partition"] = commit.partition
    if commit.frame is not None:
        doc["frame"] = float(commit.frame)
    if commit.lease is not None:
        lease = commit.lease
        doc["lease"] = {
            "partition": lease.partition,
            "holder": lease.holder,
            "epoch": lease.epoch,
            "expires": float(lease.expires),
        }
    return doc


def encode_recent(commit: Commit, log_doc: Mapping[str, Any]) -> dict[str, Any]:
    """The commit as followers read it, made from its log document ``log_doc`` (nothing is
    encoded twice): a put that appended observations carries those (``tail``) instead of
    the whole history, which a follower at ``rev - 1`` has already (a 64-entry history is
    ~90 % of an anchor document)."""
    ops = []
    for op, entry in zip(commit.ops, log_doc["ops"], strict=True):
        if op.appended < 0 or op.anchor is None:
            ops.append(entry)
            continue
        history = entry["doc"]["history"]
        tail = history[len(history) - op.appended :] if op.appended else []
        ops.append({**entry, "doc": {**entry["doc"], "history": []}, "tail": tail})
    return {**log_doc, "ops": ops}


def decode_recent(
    doc: Mapping[str, Any], current: Callable[[str], Anchor | None], history_limit: int
) -> Commit | None:
    """A commit of ``anchor_log_recent`` on the state of a follower that applied every
    commit before it; ``None`` when the follower's state does not fit a delta (read the
    commit from the log instead).

    Raises:
        InvalidAnchorError: the document is not a commit of this format.
    """
    commit = decode_commit(doc)
    ops = []
    for op, entry in zip(commit.ops, doc.get("ops", ()), strict=True):
        tail = entry.get("tail")
        if tail is None or op.anchor is None:
            ops.append(op)
            continue
        previous = current(op.symbol)
        if previous is None or previous.symbol != op.symbol or previous.rev != op.rev - 1:
            return None
        try:
            added = tuple(decode_observation(o) for o in tail)
        except (KeyError, TypeError, ValueError) as exc:
            raise InvalidAnchorError(f"invalid commit {doc.get('_id')!r}: {exc}") from exc
        history = (*previous.history, *added)[-history_limit:] if history_limit > 0 else ()
        ops.append(dataclasses.replace(op, anchor=op.anchor.replace(history=history)))
    return dataclasses.replace(commit, ops=tuple(ops))


def decode_commit(doc: Mapping[str, Any]) -> Commit:
    """Raises: InvalidAnchorError: the document is not a commit of this format."""
    try:
        ops = []
        for entry in doc.get("ops", ()):
            kind = OpKind(entry["k"])
            raw = entry.get("doc")
            anchor = decode_anchor(raw) if raw is not None else None
            if kind is not OpKind.DELETE and anchor is None:
                raise InvalidAnchorError(f"a {kind.value} without a document")
            ops.append(
                Op(kind, str(entry["s"]), int(entry["rev"]), anchor, entry.get("into") or None)
            )
        raw_lease = doc.get("lease")
        lease = (
            Lease(
                str(raw_lease["partition"]),
                str(raw_lease["holder"]),
                int(raw_lease["epoch"]),
                float(raw_lease["expires"]),
            )
            if raw_lease
            else None
        )
        frame = doc.get("frame")
        return Commit(
            seq=int(doc["seq"]),
            t=from_datetime(doc["t"]),
            origin=str(doc.get("origin", "")),
            ops=tuple(ops),
            partition=str(doc.get("partition", "")),
            frame=float(frame) if frame is not None else None,
            lease=lease,
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise InvalidAnchorError(f"invalid commit {doc.get('_id')!r}: {exc}") from exc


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
        write_deadline_s: how long an append keeps retrying while the database is down.
    """

    def __init__(
        self, db: AsyncDatabase[dict[str, Any]], holder: str, *, write_deadline_s: float = 10.0
    ) -> None:
        self.db = db
        self.symbols = MongoSymbols(db, holder)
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
        """Copy a durable commit into ``anchor_log_recent`` for the followers (best effort:
        a follower that misses it reads the commit from the log), and trim that collection.
        On FerretDB every read scans its collection, so followers read this small one."""
        recent = self.db[RECENT]
        try:
            await recent.insert_one(encode_recent(commit, log_doc))
            if commit.seq % RECENT_TRIM_EVERY == 0:
                floor = log_key(max(commit.seq - RECENT_KEEP, 0))
                await recent.delete_many({"_id": {"$lt": floor}})
        except mongo_errors.PyMongoError as exc:
            log.warning("commit %d not copied for the followers: %s", commit.seq, exc)

    async def read_recent(self, after: int) -> list[dict[str, Any]]:
        """The documents of ``anchor_log_recent`` after commit ``after``, in order.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        query = {"_id": {"$gt": log_key(after)}}
        docs = await call(lambda: self.db[RECENT].find(query).to_list(None))
        docs.sort(key=lambda d: str(d["_id"]))
        return docs

    async def _is_ours(self, seq: int, cid: str) -> bool:
        doc = await call(lambda: self._log.find_one({"_id": log_key(seq)}, {"cid": 1}))
        return doc is not None and doc.get("cid") == cid

    async def read(self, seq: int) -> Commit | None:
        doc = await call(lambda: self._log.find_one({"_id": log_key(seq)}))
        if doc is None:
            return None
        return decode_commit(doc)

    async def read_run(self, first: int, count: int) -> list[Commit]:
        """The commits ``first .. first + count - 1`` up to the first missing one, looked up
        concurrently (a follower that fell behind catches up at the database's throughput,
        not at one round trip per commit).

        Raises:
            StoreUnavailableError: the database is unreachable.
            InvalidAnchorError: a commit is damaged.
        """
        found = await asyncio.gather(*(self.read(first + i) for i in range(count)))
        out: list[Commit] = []
        for commit in found:
            if commit is None:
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
        docs = await call(lambda: self._log.find(query, batch_size=500).to_list(None))
        commits = []
        for doc in docs:
            try:
                commits.append(decode_commit(doc))
            except InvalidAnchorError as exc:
                log.warning("ignoring a damaged commit: %s", exc)
        commits.sort(key=lambda c: c.seq)
        return commits

    async def compacted(self) -> int:
        """Commits up to this number may have been deleted by compaction.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        doc = await call(lambda: self.db[META].find_one({"_id": "compacted"}))
        return int(doc["seq"]) if doc else 0

    async def delete(self, seqs: Sequence[int], *, below: int) -> int:
        """Delete superseded commits (one scan per thousand) and raise the compaction mark.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        deleted = 0
        for start in range(0, len(seqs), 1000):
            keys = [log_key(s) for s in seqs[start : start + 1000]]
            result = await call(lambda keys=keys: self._log.delete_many({"_id": {"$in": keys}}))  # type: ignore[misc]
            deleted += int(result.deleted_count)
        if seqs:
            mark = {"_id": "compacted", "seq": below}
            current = await self.compacted()
            if below > current:
                await call(
                    lambda: self.db[META].replace_one({"_id": "compacted"}, mark, upsert=True)
                )
        return deleted

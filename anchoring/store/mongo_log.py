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

import bson
from bson.binary import Binary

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
    encode_observation,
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
SLOTS: Final = "anchor_log_slots"
HEADS: Final = "anchor_log_heads"
RECENT: Final = "anchor_log_recent"  # the followers' copies before slots (dropped with a space)
SLOT_COUNT: Final = 8  # commits kept in SLOTS, one document each


def slot_key(seq: int) -> str:
    """The ``_id`` of the slot that holds the followers' copy of commit ``seq``."""
    return f"slot-{seq % SLOT_COUNT}"


def log_key(seq: int) -> str:
    """The ``_id`` of commit ``seq``."""
    return f"{seq:012d}"


def _pack(value: Mapping[str, Any]) -> Binary:
    return Binary(bson.encode(value))


def _unpack(raw: Any, what: str) -> dict[str, Any]:
    if not isinstance(raw, bytes):
        raise InvalidAnchorError(f"{what} is not binary")
    try:
        return dict(bson.decode(raw))
    except bson.errors.BSONError as exc:
        raise InvalidAnchorError(f"{what} is not a BSON document: {exc}") from exc


def encode_commit(commit: Commit, cid: str) -> dict[str, Any]:
    ops = []
    for op in commit.ops:
        entry: dict[str, Any] = {"s": op.symbol, "k": op.kind.value, "rev": op.rev}
        if op.anchor is not None:
            doc = encode_anchor(op.anchor, rev=op.rev, updated=commit.t)
            # Opaque BSON, not sub-documents: FerretDB converts every element of every
            # document it reads or writes (module docs), a blob costs it one element.
            entry["h"] = _pack({"h": doc.pop("history")})
            entry["a"] = _pack(doc)
        if op.merged_into:
            entry["into"] = op.merged_into
        ops.append(entry)
    doc = {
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
    """The commit as followers read it, made from its log document ``log_doc`` (the
    anchors are not encoded twice): a put that appended observations carries those
    (``tail``) instead of the whole history, which a follower at ``rev - 1`` has already
    (a 64-entry history is ~80 % of an anchor document)."""
    ops = []
    for op, entry in zip(commit.ops, log_doc["ops"], strict=True):
        if op.appended < 0 or op.anchor is None:
            ops.append(entry)
            continue
        added = op.anchor.history[len(op.anchor.history) - op.appended :] if op.appended else ()
        delta = {key: value for key, value in entry.items() if key != "h"}
        delta["tail"] = _pack({"h": [encode_observation(o) for o in added]})
        ops.append(delta)
    return {**log_doc, "ops": ops}


def _entry_document(entry: Mapping[str, Any]) -> dict[str, Any] | None:
    """The anchor document of a log entry: packed (``a`` and ``h``), or as sub-documents
    (``doc``, written before the log was packed)."""
    if "a" in entry:
        doc = _unpack(entry["a"], "an anchor")
        doc["history"] = _unpack(entry["h"], "a history")["h"] if "h" in entry else []
        return doc
    raw = entry.get("doc")
    return dict(raw) if raw is not None else None


def _tail(entry: Mapping[str, Any]) -> list[Any] | None:
    raw = entry.get("tail")
    if raw is None or isinstance(raw, list):  # a list: written before the log was packed
        return raw
    tail: list[Any] = _unpack(raw, "a history tail")["h"]
    return tail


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
        tail = _tail(entry)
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
            raw = _entry_document(entry)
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
        """Copy a durable commit into its slot for the followers, then raise this process's
        head (best effort: a follower that misses the copy reads the commit from the log).

        Followers poll the heads, a few tiny documents, and read a slot only when a head is
        past them: both by primary key, the only read FerretDB does not answer with a scan
        (module docs). The copy goes first, so a follower that sees a head finds its slot.
        """
        try:
            copy = {**encode_recent(commit, log_doc), "_id": slot_key(commit.seq)}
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
        docs = []
        for seq in range(max(after + 1, head - SLOT_COUNT + 1), head + 1):
            doc = await call(lambda seq=seq: self.db[SLOTS].find_one({"_id": slot_key(seq)}))  # type: ignore[misc]
            if doc is not None and doc.get("seq") == seq:
                docs.append(doc)
        return head, docs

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

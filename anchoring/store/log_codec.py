"""Commit ↔ ``anchor_log`` document codec, with history deltas.

A commit document (``_id`` = the sequence number, zero-padded)::

    {_id: "000000000042", seq: 42, cid: "<commit id>", t: Date, origin: "host:pid:x",
     partition?: "kitchen", frame?: 1700000000.5,
     lease?: {partition, holder, epoch, expires},
     symbols: ["cup-4", ...],                         # multikey index: commits by symbol
     ops: [{s: "cup-4", k: "create" | "put" | "delete", rev: 3, into?: "cup-1",
            a?: BinData(BSON anchor document without its history, codec),
            h?: BinData(BSON {h: [observation, ...]}),      # a keyframe: the whole history
            tail?: BinData(BSON {h: [observation, ...]})},  # a delta: what it appended
           ...]}

**Packed.** Each anchor is BSON inside a binary field, not sub-documents: FerretDB converts
every element of every document it reads or writes, and an anchor with a 64-entry history
has ~1,000 of them (measured on v1.24.2 / SQLite: a frame commit's insert 30 → 9 ms).

**Deltas.** A put that only appended observations to revision ``rev - 1`` carries those
(``tail``) instead of the whole history, except at every ``KEYFRAME_EVERY``-th revision
(:attr:`~anchoring.store.log.Op.is_delta`): the history is ~80 % of an anchor document, so a
frame commit is ~4x smaller. A delta is read on top of the state it follows
(:class:`CommitDecoder`). Compaction keeps an anchor's newest keyframe and the deltas after it
(:mod:`anchoring.store.store`), so whoever reads the log in order can always rebuild it; a
reader that finds a delta not fitting its state (it skipped commits that compaction
superseded) skips that anchor's deltas until its next keyframe, at most ``KEYFRAME_EVERY``
revisions later.

Commits written before the log was packed (``doc``: the anchor as sub-documents) still read.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Callable, Iterable, Mapping
from typing import Any, Final

import bson
from bson.binary import Binary

from anchoring.errors import InvalidAnchorError
from anchoring.model import Anchor
from anchoring.store.codec import (
    decode_anchor,
    decode_observation,
    encode_anchor,
    from_datetime,
    to_datetime,
)
from anchoring.store.log import Commit, Lease, Op, OpKind

log = logging.getLogger(__name__)

_MISSING: Final = object()

State = Callable[[str], Anchor | None]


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
    """The ``anchor_log`` document of ``commit`` (module docs); ``cid`` identifies this
    attempt, so that a retried insert can tell its own earlier success from a lost race."""
    ops = []
    for op in commit.ops:
        entry: dict[str, Any] = {"s": op.symbol, "k": op.kind.value, "rev": op.rev}
        if op.anchor is not None:
            doc = encode_anchor(op.anchor, rev=op.rev, updated=commit.t)
            history = doc.pop("history")
            entry["a"] = _pack(doc)
            if op.is_delta:
                entry["tail"] = _pack({"h": history[len(history) - op.appended :]})
            else:
                entry["h"] = _pack({"h": history})
        if op.merged_into:
            entry["into"] = op.merged_into
        ops.append(entry)
    out: dict[str, Any] = {
        "_id": log_key(commit.seq),
        "seq": commit.seq,
        "cid": cid,
        "t": to_datetime(commit.t),
        "origin": commit.origin,
        "symbols": [op.symbol for op in commit.ops],
        "ops": ops,
    }
    if commit.partition:
        out["partition"] = commit.partition
    if commit.frame is not None:
        out["frame"] = float(commit.frame)
    if commit.lease is not None:
        lease = commit.lease
        out["lease"] = {
            "partition": lease.partition,
            "holder": lease.holder,
            "epoch": lease.epoch,
            "expires": float(lease.expires),
        }
    return out


class CommitDecoder:
    """Reads ``anchor_log`` documents on top of a state: a delta needs the revision of its
    anchor that it follows.

    Parameters:
        state: the reader's anchors (``symbol → anchor``), as of the commit before the
            first one decoded.
        history_limit: observations kept per anchor when a delta is added.

    Attributes:
        awaiting_: anchors whose delta did not fit the state; their deltas are skipped until
            their next keyframe (module docs).
    """

    def __init__(self, state: State, history_limit: int) -> None:
        self.state = state
        self.history_limit = history_limit
        self.awaiting_: set[str] = set()

    def decode(
        self, doc: Mapping[str, Any], overlay: Mapping[str, Anchor | None] | None = None
    ) -> Commit:
        """The commit of ``doc``, its deltas added to ``overlay`` (anchors that commits
        decoded before it changed; ``None``: deleted) or else to the state.

        Raises:
            InvalidAnchorError: the document is not a commit of this format.
        """
        changed = overlay if overlay is not None else {}
        try:
            ops = [
                op for entry in doc.get("ops", ()) if (op := self._op(entry, changed)) is not None
            ]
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

    def decode_run(self, docs: Iterable[Mapping[str, Any]]) -> list[Commit]:
        """Consecutive commits, in order of sequence number, each decoded on top of those
        before it. Damaged documents are skipped with a warning."""
        overlay: dict[str, Anchor | None] = {}
        out = []
        for doc in sorted(docs, key=lambda d: int(d.get("seq", 0))):
            try:
                commit = self.decode(doc, overlay)
            except InvalidAnchorError as exc:
                log.warning("ignoring a damaged commit: %s", exc)
                continue
            for op in commit.ops:
                overlay[op.symbol] = op.anchor if op.kind is not OpKind.DELETE else None
            out.append(commit)
        return out

    def _op(self, entry: Mapping[str, Any], overlay: Mapping[str, Anchor | None]) -> Op | None:
        kind = OpKind(entry["k"])
        symbol, rev = str(entry["s"]), int(entry["rev"])
        into = entry.get("into") or None
        if "a" not in entry:  # no anchor (a deletion), or written before the log was packed
            raw = entry.get("doc")
            anchor = decode_anchor(raw) if raw is not None else None
            if kind is not OpKind.DELETE and anchor is None:
                raise InvalidAnchorError(f"a {kind.value} without a document")
            self.awaiting_.discard(symbol)
            return Op(kind, symbol, rev, anchor, into)
        if "tail" in entry and symbol in self.awaiting_:
            return None  # a delta on a state this reader does not have (module docs)
        doc = _unpack(entry["a"], "an anchor")
        if "tail" not in entry:  # a keyframe
            doc["history"] = _unpack(entry["h"], "a history")["h"] if "h" in entry else []
            self.awaiting_.discard(symbol)
            return Op(kind, symbol, rev, decode_anchor(doc), into)
        tail = _unpack(entry["tail"], "a history tail")["h"]
        found = overlay.get(symbol, _MISSING)
        previous = self.state(symbol) if found is _MISSING else found
        if not isinstance(previous, Anchor) or previous.rev != rev - 1:
            have = previous.rev if isinstance(previous, Anchor) else "none"
            log.warning(
                "%s: revision %d does not follow revision %s; waiting for its next keyframe",
                symbol,
                rev,
                have,
            )
            self.awaiting_.add(symbol)
            return None
        added = tuple(decode_observation(o) for o in tail)
        limit = self.history_limit
        history = (*previous.history, *added)[-limit:] if limit > 0 else ()
        doc["history"] = []
        anchor = decode_anchor(doc)
        return Op(kind, symbol, rev, dataclasses.replace(anchor, history=history), into, len(tail))

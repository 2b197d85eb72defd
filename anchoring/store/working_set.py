"""WorkingSet: the one owner of the anchor space of a process.

It owns the anchors (in an :class:`~anchoring.store.index.AnchorIndex`), their revisions,
the symbol numbers seen, the partition leases, the position in the commit log, validation,
the pre-commit hooks and the change listeners. Every writer — perception frames, REST,
merges, the tracker (through the frame), the semantic layer's hypernyms — commits through
:meth:`WorkingSet.apply` or :meth:`WorkingSet.transact`, one commit at a time:

1. the batch is checked against the current state; an update whose base revision is stale
   is rebased (its ``rebase`` function re-applied on the current anchor) or refused with
   :class:`~anchoring.errors.ConflictError`;
2. the hooks fill in derived fields (hypernym paths) before anything is written, so each
   anchor is written once;
3. the commit is appended to the log at the next sequence number; if another process took
   that number, its commits are read and applied first and the batch is checked again;
4. the index is changed and the listeners hear of the commit, once, after it is durable.

Commits made by other processes arrive through :meth:`WorkingSet.receive` (the store's
follower) and reach the listeners the same way. The in-memory anchor space
(:class:`~anchoring.management.space.MemorySpace`) and the MongoDB store
(:class:`~anchoring.store.store.AnchorStore`) are this class over different logs.
"""

from __future__ import annotations

import asyncio
import itertools
import logging
import os
import random
import socket
import time
import uuid
from collections.abc import Awaitable, Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Final

from anchoring.errors import (
    AnchorNotFoundError,
    ConflictError,
    DuplicateFrameError,
    DuplicateSymbolError,
    InvalidAnchorError,
    PartitionLeaseError,
    StoreWriteError,
)
from anchoring.model import Anchor, ChangeKind, make_symbol, normalize_category, symbol_number
from anchoring.store.batch import AnchorChange, Write, WriteBatch, WriteKind
from anchoring.store.index import AnchorIndex, AnchorQuery
from anchoring.store.log import Commit, CommitLog, Lease, Op, OpKind, SequenceTakenError

log = logging.getLogger(__name__)

Listener = Callable[[Sequence[AnchorChange]], None]
Hook = Callable[[list[Anchor]], list[Anchor]]
"""Called with the anchors a commit is about to write; returns them with derived fields
filled (same symbols, same order). Runs under the commit lock: memory only, no I/O."""
Build = Callable[[], WriteBatch | Awaitable[WriteBatch]]

READ_AHEAD: Final = 8  # commits read at once while catching up


def process_id() -> str:
    """A name for this process that no other process of the anchor space has."""
    configured = os.environ.get("ANCHOR_PROCESS_ID")
    if configured:
        return configured
    return f"{socket.gethostname()}:{os.getpid()}:{uuid.uuid4().hex[:6]}"


@dataclass(slots=True)
class CommitStats:
    """Counters of the working set (``anchor_log_*`` in the server's ``/metrics``)."""

    commits: int = 0  # commits this process appended
    followed: int = 0  # commits of other processes applied
    writes: int = 0  # anchor writes in the commits this process appended
    retries: int = 0  # appends that lost the race for a sequence number
    rebased: int = 0  # updates re-applied on a newer revision
    refused: int = 0  # commits refused for a stale revision
    vanished: int = 0  # rebasable updates dropped: their anchor was deleted meanwhile


class WorkingSet:
    """The anchors of one anchor space in memory, and the only way to change them.

    Args:
        log: where commits are appended and read back.
        history_limit: volatile-history entries kept per anchor.
        origin: this process's name in the log (default :func:`process_id`).
    """

    def __init__(
        self, log: CommitLog, *, history_limit: int = 64, origin: str | None = None
    ) -> None:
        self.log = log
        self.history_limit = history_limit
        self.origin = origin or process_id()
        self.commit_deadline_s = 30.0  # how long a commit keeps losing races before it fails
        self.index = AnchorIndex()
        self.revision = 0  # sequence number of the last commit applied
        self.stats = CommitStats()
        self._revs: dict[str, int] = {}  # every symbol ever stored → its last revision
        self._numbers: dict[str, int] = {}  # highest symbol number seen per category
        self._leases: dict[str, Lease] = {}
        self._frames: dict[str, float] = {}  # partition → newest frame stamp committed
        self._listeners: list[Listener] = []
        self._hooks: list[Hook] = []
        self._lock = asyncio.Lock()

    # -- listeners and hooks ------------------------------------------------------------

    def add_listener(self, listener: Listener) -> None:
        """Call ``listener`` with the changes of every commit, after it is durable."""
        self._listeners.append(listener)

    def remove_listener(self, listener: Listener) -> None:
        """Raises: ValueError: the listener was not added."""
        self._listeners.remove(listener)

    def add_hook(self, hook: Hook) -> None:
        """Let ``hook`` fill derived fields of every anchor before it is written."""
        self._hooks.append(hook)

    def remove_hook(self, hook: Hook) -> None:
        """Raises: ValueError: the hook was not added."""
        self._hooks.remove(hook)

    def _notify(self, changes: Sequence[AnchorChange]) -> None:
        for listener in list(self._listeners):
            try:
                listener(changes)
            except Exception:
                # A listener's bug must not make an acknowledged write look failed.
                log.exception("anchor change listener %r failed", listener)

    # -- reads ----------------------------------------------------------------------------

    def revision_of(self, symbol: str) -> int:
        """The revision of a symbol (0: never stored); deleted symbols keep theirs."""
        return self._revs.get(symbol, 0)

    def lease(self, partition: str) -> Lease | None:
        """The lease of a perception partition as the log has it."""
        return self._leases.get(partition)

    def last_frame(self, partition: str) -> float | None:
        """The stamp of the newest frame of ``partition`` in the anchor space."""
        return self._frames.get(partition)

    # -- symbols --------------------------------------------------------------------------

    async def allocate_symbols(self, category: str, count: int = 1) -> list[str]:
        """Reserve ``count`` new symbols ``category-N``, unique across restarts and processes.

        Raises:
            InvalidAnchorError: ``category`` is not a valid class symbol.
            StoreUnavailableError: the database is unreachable.
        """
        category = normalize_category(category)
        if count < 1:
            return []
        numbers = await self.log.symbols.allocate(category, count, self._numbers.get(category, 0))
        for n in numbers:
            self._numbers[category] = max(self._numbers.get(category, 0), n)
        return [make_symbol(category, n) for n in numbers]

    async def allocate_symbol(self, category: str) -> str:
        """Reserve one new symbol for ``category`` (see :meth:`allocate_symbols`)."""
        return (await self.allocate_symbols(category, 1))[0]

    def note_external_symbols(self, symbols: Iterable[str]) -> None:
        """Make allocation skip the numbers of symbols made without :meth:`allocate_symbols`."""
        for symbol in symbols:
            category, number = symbol_number(symbol)
            self._numbers[category] = max(self._numbers.get(category, 0), number)

    # -- commits --------------------------------------------------------------------------

    async def apply(self, batch: WriteBatch, *, notify: bool = True) -> list[AnchorChange]:
        """Commit a batch (see the module docs); return the changes the listeners hear.

        Raises:
            DuplicateSymbolError: a create names a symbol that exists, or existed.
            AnchorNotFoundError: an update or delete names a missing symbol.
            InvalidAnchorError: the batch names a symbol twice.
            ConflictError: an update without ``rebase`` was based on a replaced revision.
            PartitionLeaseError: a frame of a partition whose lease another process holds.
            StoreUnavailableError: the database is unreachable; nothing was committed.
            StoreWriteError: the database refused the commit.
        """
        if not batch and batch.lease is None:
            return []
        return await self.transact(lambda: batch, notify=notify)

    async def transact(self, build: Build, *, notify: bool = True) -> list[AnchorChange]:
        """Commit the batch ``build`` makes from the current state, under the commit lock.

        ``build`` is called again after the state moved on (another process committed
        first), so a batch computed from the state, such as a merge, is never stale.

        Raises:
            As :meth:`apply`, for the batch ``build`` returns.
        """
        async with self._lock:
            deadline = time.monotonic() + self.commit_deadline_s
            for attempt in itertools.count():
                result = build()
                batch = await result if isinstance(result, Awaitable) else result
                if not batch and batch.lease is None:
                    return []
                commit = self._prepare(batch)
                try:
                    await self.log.append(commit)
                except SequenceTakenError:
                    self.stats.retries += 1
                    if time.monotonic() > deadline:
                        raise StoreWriteError(
                            f"gave up committing after {attempt + 1} attempts in "
                            f"{self.commit_deadline_s:.0f} s: other processes kept committing "
                            "first"
                        ) from None
                    await self._catch_up()
                    # Random back-off breaks the symmetry of processes that keep colliding.
                    await asyncio.sleep(random.uniform(0.0, min(0.002 * 2**attempt, 0.2)))
                    continue
                self.stats.commits += 1
                self.stats.writes += len(commit.ops)
                changes = self._apply(commit)
                if notify:
                    self._notify(changes)
                return changes
        raise AssertionError("unreachable")

    def _prepare(self, batch: WriteBatch) -> Commit:
        """The commit of ``batch`` on the current state (validated, rebased, hooked).

        Raises:
            As :meth:`apply`.
        """
        if batch.partition:
            holder = self._leases.get(batch.partition)
            if holder is not None and holder.holder != self.origin and batch.lease is None:
                raise PartitionLeaseError(
                    f"partition {batch.partition!r} is anchored by {holder.holder}"
                )
            last = self._frames.get(batch.partition)
            if batch.frame is not None and last is not None and batch.frame <= last:
                raise DuplicateFrameError(batch.partition, batch.frame)
        seen: set[str] = set()
        for write in batch.writes:
            if write.symbol in seen:
                raise InvalidAnchorError(f"symbol {write.symbol!r} appears twice in one batch")
            seen.add(write.symbol)
        pending: dict[str, Anchor] = {}  # symbol → state after the earlier writes
        kinds: list[tuple[Write, str, Anchor | None]] = []
        for write in batch.writes:
            if write.kind is WriteKind.CREATE:
                if write.symbol in self.index or write.symbol in self._revs:
                    raise DuplicateSymbolError(write.symbol)
                assert write.anchor is not None
                pending[write.symbol] = write.anchor
                kinds.append((write, write.symbol, write.anchor))
            elif write.kind is WriteKind.DELETE:
                if write.symbol not in self.index or write.symbol in pending:
                    raise AnchorNotFoundError(write.symbol)
                kinds.append((write, write.symbol, None))
            else:
                new = self._resolve_update(write, pending)
                if new is None:  # deleted meanwhile: a frame's update of it has no object
                    self.stats.vanished += 1
                    continue
                if new.symbol in pending:  # merged into an anchor written earlier in the batch
                    kinds = [(w, s, new if s == new.symbol else a) for w, s, a in kinds]
                else:
                    kinds.append((write, new.symbol, new))
                pending[new.symbol] = new
        written = [a for _, _, a in kinds if a is not None]
        for hook in self._hooks:
            written = hook(written)
        hooked = iter(written)
        ops: list[Op] = []
        for write, symbol, state in kinds:
            rev = self._revs.get(symbol, 0) + 1
            if state is None:
                ops.append(Op(OpKind.DELETE, symbol, rev, None, write.merged_into))
                continue
            anchor = next(hooked)
            if len(anchor.history) > self.history_limit:
                anchor = anchor.replace(history=anchor.history[-self.history_limit :], rev=rev)
            elif anchor.rev != rev:
                anchor = anchor.replace(rev=rev)
            if write.kind is WriteKind.CREATE:
                ops.append(Op(OpKind.CREATE, symbol, rev, anchor))
                continue
            previous = self.index.get(symbol)
            appended = _appended(previous, anchor, self.history_limit) if previous else -1
            ops.append(Op(OpKind.PUT, symbol, rev, anchor, appended=appended))
        return Commit(
            self.revision + 1,
            time.time(),
            self.origin,
            tuple(ops),
            batch.partition,
            batch.frame,
            batch.lease,
        )

    def _resolve_update(self, write: Write, pending: dict[str, Anchor]) -> Anchor | None:
        """The state an update writes: as given, rebased on a newer revision, or ``None``
        when a rebasable update's anchor was deleted meanwhile.

        Raises:
            AnchorNotFoundError: the anchor does not exist (and the update has no rebase).
            ConflictError: the update is stale and has no rebase.
        """
        assert write.anchor is not None
        current = self.index.get(write.symbol)
        if current is None:
            if write.rebase is not None and write.symbol in self._revs:
                return None
            raise AnchorNotFoundError(write.symbol)
        stale = current.symbol != write.symbol or current.rev != write.base
        if current.symbol in pending:  # merged into an anchor this batch writes already
            current, stale = pending[current.symbol], True
        if not stale:
            return write.anchor
        if write.rebase is None:
            self.stats.refused += 1
            raise ConflictError(write.symbol, write.base or 0, self.revision_of(current.symbol))
        self.stats.rebased += 1
        rebased = write.rebase(current)
        if rebased.symbol != current.symbol:
            raise InvalidAnchorError(
                f"a rebase of {write.symbol!r} returned {rebased.symbol!r}, not {current.symbol!r}"
            )
        return rebased.replace(rev=current.rev) if rebased.rev != current.rev else rebased

    def _apply(self, commit: Commit) -> list[AnchorChange]:
        """Apply a durable commit to the index (own or another process's)."""
        changes: list[AnchorChange] = []
        for op in commit.ops:
            self._revs[op.symbol] = op.rev
            category, number = symbol_number(op.symbol)
            self._numbers[category] = max(self._numbers.get(category, 0), number)
            if op.kind is OpKind.DELETE:
                self.index.remove(op.symbol, merged_into=op.merged_into)
                kind = ChangeKind.MERGED if op.merged_into else ChangeKind.DELETED
                changes.append(AnchorChange(kind, op.symbol, None, commit.t, op.merged_into))
                continue
            assert op.anchor is not None
            self.index.put(op.anchor)
            kind = ChangeKind.CREATED if op.kind is OpKind.CREATE else ChangeKind.UPDATED
            changes.append(AnchorChange(kind, op.symbol, op.anchor, commit.t))
        if commit.lease is not None:
            self._leases[commit.lease.partition] = commit.lease
        if commit.partition and commit.frame is not None:
            self._frames[commit.partition] = max(
                commit.frame, self._frames.get(commit.partition, commit.frame)
            )
        self.revision = commit.seq
        self._applied(commit)
        return changes

    def _applied(self, commit: Commit) -> None:
        """Called after a commit is applied (the store keeps its compaction books here)."""

    # -- perception partitions ----------------------------------------------------------

    def holds(self, partition: str, now: float | None = None) -> bool:
        """Whether this process holds an unexpired lease of ``partition``."""
        lease = self._leases.get(partition)
        now = time.time() if now is None else now
        return lease is not None and lease.holder == self.origin and lease.expires > now

    async def take_lease(self, partition: str, ttl_s: float) -> Lease:
        """Take or renew the lease of a perception partition for ``ttl_s`` seconds.

        The lease is a commit of the log, so every process agrees who holds it, and a frame
        committed by a process that lost it is refused (the lease epoch fences it).

        Raises:
            PartitionLeaseError: another process holds an unexpired lease.
            StoreUnavailableError: the database is unreachable.
        """
        taken: list[Lease] = []

        def build() -> WriteBatch:
            now = time.time()
            current = self._leases.get(partition)
            if current is not None and current.holder != self.origin and current.expires > now:
                raise PartitionLeaseError(
                    f"partition {partition!r} is anchored by {current.holder} for "
                    f"{current.expires - now:.1f} s more"
                )
            if current is None:
                epoch = 1
            else:
                epoch = current.epoch + (0 if current.holder == self.origin else 1)
            taken[:] = [Lease(partition, self.origin, epoch, now + ttl_s)]
            return WriteBatch(partition=partition, lease=taken[0])

        await self.transact(build)
        return taken[0]

    # -- other processes' commits ----------------------------------------------------------

    async def catch_up(self) -> int:
        """Read and apply the commits other processes appended; return how many.

        Raises:
            StoreUnavailableError: the database is unreachable (those read before stay
                applied).
        """
        async with self._lock:
            return await self._catch_up()

    async def _catch_up(self) -> int:
        count, ahead = 0, 1
        while True:
            commits = await self.log.read_run(self.revision + 1, ahead)
            for commit in commits:
                self.receive(commit)
            count += len(commits)
            if len(commits) < ahead:
                return count
            ahead = min(2 * ahead, READ_AHEAD)

    def receive(self, commit: Commit) -> bool:
        """Apply the next commit of another process (the caller holds the commit lock or
        runs between commits); return whether it was applied (not old, not a gap).
        """
        if commit.seq != self.revision + 1:
            return False
        self.stats.followed += 1
        self._notify(self._apply(commit))
        return True

    # -- writes built from the current state ---------------------------------------------

    async def create(self, anchor: Anchor) -> Anchor:
        """Insert a new anchor; return it as stored.

        Raises:
            DuplicateSymbolError: an anchor with this symbol exists, or existed.
            StoreUnavailableError: the database is unreachable; nothing was written.
        """
        return _stored(await self.apply(WriteBatch().create(anchor)))

    async def update(self, anchor: Anchor) -> Anchor:
        """Replace an anchor by ``anchor``, a changed copy of its current revision.

        Raises:
            AnchorNotFoundError: no anchor has this symbol.
            ConflictError: the anchor changed since ``anchor`` was read from it.
            StoreUnavailableError: the database is unreachable; nothing was written.
        """
        return _stored(await self.apply(WriteBatch().update(anchor)))

    async def delete(self, symbol: str) -> Anchor:
        """Delete an anchor (its symbol is never reused) and return its last state.

        Raises:
            AnchorNotFoundError: no anchor has this symbol.
            StoreUnavailableError: the database is unreachable; nothing was written.
        """
        last: list[Anchor] = []

        def build() -> WriteBatch:
            anchor = self.index.get(symbol)
            if anchor is None:
                raise AnchorNotFoundError(symbol)
            last[:] = [anchor]
            return WriteBatch().delete(anchor.symbol)

        await self.transact(build)
        return last[0]

    async def merge(self, keep: str, absorbed: Sequence[str]) -> Anchor:
        """Merge anchors into ``keep``: their symbols stay valid as aliases of the keeper.

        The keeper keeps its attributes; the histories are interleaved by time. Built from
        the state at commit time, so a merge never undoes a frame that landed before it.

        Raises:
            AnchorNotFoundError: one of the symbols does not exist.
            InvalidAnchorError: ``keep`` is among ``absorbed``.
            StoreUnavailableError: the database is unreachable.
        """
        return _stored(await self.merge_changes(keep, absorbed))

    async def merge_changes(self, keep: str, absorbed: Sequence[str]) -> list[AnchorChange]:
        """:meth:`merge`, returning the commit's changes (the keeper's update first).

        Raises:
            As :meth:`merge`.
        """

        def build() -> WriteBatch:
            keeper = self.index.get(keep)
            if keeper is None:
                raise AnchorNotFoundError(keep)
            found: dict[str, Anchor] = {}  # an anchor named twice (or by an alias) merges once
            for symbol in absorbed:
                other = self.index.get(symbol)
                if other is None:
                    raise AnchorNotFoundError(symbol)
                if other.symbol == keeper.symbol:
                    raise InvalidAnchorError(f"cannot merge {symbol!r} into itself")
                found[other.symbol] = other
            others = list(found.values())
            merged_ids = list(keeper.merged)
            history = list(keeper.history)
            for other in others:
                merged_ids.extend([other.symbol, *other.merged])
                history.extend(other.history)
            history.sort(key=lambda o: o.t)
            new = keeper.replace(
                merged=tuple(dict.fromkeys(merged_ids)),
                history=tuple(history[-self.history_limit :]),
                created=min([keeper.created, *(o.created for o in others)]),
                last_seen=max([keeper.last_seen, *(o.last_seen for o in others)]),
            )
            batch = WriteBatch().update(new)
            for other in others:
                batch.delete(other.symbol, merged_into=new.symbol)
            return batch

        return await self.transact(build)

    async def set_hypernyms(self, synset: str, hypernyms: Sequence[str]) -> int:
        """Set the hypernym-path field of every anchor of ``synset``; return how many changed.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        wanted = tuple(dict.fromkeys(hypernyms))

        def with_hypernyms(anchor: Anchor) -> Anchor:
            return anchor.replace(hypernyms=wanted)

        batch = WriteBatch()
        for symbol in self.index.symbols(AnchorQuery(synset=synset)):
            anchor = self.index.get(symbol)
            if anchor is not None and anchor.hypernyms != wanted:
                batch.update(with_hypernyms(anchor), rebase=with_hypernyms)
        await self.apply(batch)
        return len(batch)

    async def import_anchors(
        self,
        anchors: Iterable[Anchor],
        *,
        batch_size: int = 250,
        notify: bool = True,
        progress: Callable[[int], object] | None = None,
    ) -> int:
        """Commit many new anchors (seeding, imports), ``batch_size`` a commit; return how
        many were committed. Symbols made outside :meth:`allocate_symbols` are accounted
        for, so allocation skips them.

        Raises:
            DuplicateSymbolError: one of the symbols exists already (the commits before it
                stay).
            StoreUnavailableError: the database became unreachable (commits acknowledged
                before that stay).
        """
        total = 0
        batch = WriteBatch()
        for anchor in anchors:
            batch.create(anchor)
            if len(batch) >= batch_size:
                total += len(await self.apply(batch, notify=notify))
                if progress is not None:
                    progress(len(batch))
                batch = WriteBatch()
        if batch:
            total += len(await self.apply(batch, notify=notify))
            if progress is not None:
                progress(len(batch))
        return total


def _stored(changes: Sequence[AnchorChange]) -> Anchor:
    """The anchor as the first change of a commit stored it."""
    stored = changes[0].anchor
    assert stored is not None
    return stored


def _appended(old: Anchor, new: Anchor, limit: int, most: int = 4) -> int:
    """How many observations ``new`` appended to the history of ``old`` (at most ``most``),
    or -1 when its history is not ``old``'s plus new entries (a merge interleaved them)."""
    for k in range(most + 1):
        tail = new.history[len(new.history) - k :] if k else ()
        if (*old.history, *tail)[-limit:] == new.history:
            return k
    return -1

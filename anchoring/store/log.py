"""The commit log: the anchor space as a totally ordered sequence of commits.

Every change to the anchor space is one :class:`Commit` with a sequence number. A process
appends commit ``N + 1`` only after it has applied commits ``1..N``; the log refuses a
second commit with the same number (:class:`SequenceTakenError`: on MongoDB the unique ``_id``,
which FerretDB enforces atomically too, unlike ``findAndModify``). So two processes that
write at once cannot both succeed: the loser reads the commit that won, applies it, checks
its own writes against the anchors' new revisions and tries again. This is optimistic
concurrency control over one shared log, with the database as the arbiter, and it is what
keeps several server processes on one database in agreement (DESIGN.md, "Scale beyond
one machine").

:class:`MemoryLog` is the log of an in-memory anchor space (evaluations, simulations, unit
tests); :mod:`anchoring.store.mongo_log` keeps the log in MongoDB.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Final, Protocol

from anchoring.errors import StoreError
from anchoring.model import Anchor

# Every this many revisions an anchor's whole history is stored again, so that a reader
# rebuilds an anchor from its newest keyframe and at most this many deltas.
KEYFRAME_EVERY: Final = 16


class SequenceTakenError(StoreError):
    """Another commit has this sequence number: catch up and try again.

    Raised by :meth:`CommitLog.append`; the working set handles it and never lets it out.
    """


class OpKind(StrEnum):
    CREATE = "create"
    PUT = "put"
    DELETE = "delete"


@dataclass(frozen=True, slots=True)
class Op:
    """One anchor changed by a commit: its state at revision ``rev``, or its deletion."""

    kind: OpKind
    symbol: str
    rev: int
    anchor: Anchor | None = None
    merged_into: str | None = None
    # How many observations this put appended to the history of revision ``rev - 1`` (its
    # whole history is that one's plus these, trimmed); -1 when it rewrote the history.
    appended: int = -1

    @property
    def is_delta(self) -> bool:
        """Whether the log stores only the observations this put appended: it appended
        some or none, and its revision is not a keyframe's (:data:`KEYFRAME_EVERY`)."""
        return (
            self.kind is OpKind.PUT
            and self.anchor is not None
            and self.appended >= 0
            and self.rev % KEYFRAME_EVERY != 0
        )


@dataclass(frozen=True, slots=True)
class Lease:
    """Who anchors the frames of a perception partition, until when (epoch time)."""

    partition: str
    holder: str
    epoch: int
    expires: float


@dataclass(frozen=True, slots=True, eq=False)
class Commit:
    """One entry of the log.

    Attributes:
        seq: position in the log, from 1.
        t: when it was made (seconds since the epoch, the writer's clock).
        origin: the process that made it.
        ops: the anchors it changed, in order.
        partition: the perception partition of a frame commit ("" otherwise).
        frame: the frame's time stamp (frame commits), so a frame is anchored only once.
        lease: a partition lease taken or renewed by this commit.
    """

    seq: int
    t: float
    origin: str
    ops: tuple[Op, ...] = ()
    partition: str = ""
    frame: float | None = None
    lease: Lease | None = None


class SymbolSource(Protocol):
    """Hands out symbol numbers that no other process of the anchor space hands out."""

    async def allocate(self, category: str, count: int, floor: int) -> list[int]:
        """``count`` fresh numbers for ``category``, each above ``floor`` (the highest number
        the caller has seen used).

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        ...


class CommitLog(Protocol):
    """Where commits are appended and read back (see the module docs)."""

    @property
    def symbols(self) -> SymbolSource:
        """Where new symbol numbers come from."""
        ...

    async def append(self, commit: Commit) -> None:
        """Append ``commit`` at ``commit.seq``.

        Raises:
            SequenceTakenError: another commit has that number.
            StoreUnavailableError: the database stayed unreachable (nothing was appended,
                or the append may be retried: it is idempotent).
            StoreWriteError: the database refused the entry.
        """
        ...

    async def read_run(self, first: int, count: int) -> list[Commit]:
        """The commits ``first .. first + count - 1`` up to the first missing one.

        Raises:
            StoreUnavailableError: the database is unreachable.
        """
        ...


@dataclass
class MemorySymbols:
    """Symbol numbers of one in-memory anchor space (shared by the working sets on it)."""

    top: dict[str, int] = field(default_factory=dict)

    async def allocate(self, category: str, count: int, floor: int) -> list[int]:
        start = max(self.top.get(category, 0), floor)
        self.top[category] = start + count
        return list(range(start + 1, start + count + 1))


class MemoryLog:
    """A log in memory.

    Args:
        retain: keep the commits, so that several working sets can share this log (tests
            of concurrency); without it only the head is kept.
    """

    def __init__(self, *, retain: bool = False) -> None:
        self.symbols = MemorySymbols()
        self.retain = retain
        self.head = 0
        self._commits: dict[int, Commit] = {}

    async def append(self, commit: Commit) -> None:
        if commit.seq <= self.head:
            raise SequenceTakenError(f"commit {commit.seq} exists")
        if commit.seq != self.head + 1:
            raise StoreError(f"commit {commit.seq} would leave a gap after {self.head}")
        self.head = commit.seq
        if self.retain:
            self._commits[commit.seq] = commit

    async def read_run(self, first: int, count: int) -> list[Commit]:
        out = []
        for seq in range(first, first + count):
            commit = self._commits.get(seq)
            if commit is None:
                break
            out.append(commit)
        return out

    def commits(self) -> Sequence[Commit]:
        return [self._commits[s] for s in sorted(self._commits)]

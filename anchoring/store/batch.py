"""Write batches and change records of the anchor space.

A batch is what one writer commits at once: a frame's re-acquisitions, acquisitions and
tracked estimates, a merge, a REST request. Every update names the revision of the anchor
it was computed from (``anchor.rev`` of the copy it changed). If another commit has
replaced that revision meanwhile, the working set either *rebases* the write — calls its
``rebase`` function on the current state, so a frame's re-acquisition is re-applied on top
of a merge that landed mid-frame — or, without one, refuses the batch with
:class:`~anchoring.errors.ConflictError`. Nothing is ever written over a newer revision.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum

from anchoring.model import Anchor, ChangeKind
from anchoring.store.log import Lease

Rebase = Callable[[Anchor], Anchor]
"""Recompute a write on the current state of its anchor (which may be the keeper the
anchor was merged into)."""


class WriteKind(StrEnum):
    CREATE = "create"
    UPDATE = "update"
    DELETE = "delete"


@dataclass(frozen=True, slots=True)
class Write:
    """One write of a batch: create or update ``anchor``, or delete ``symbol``.

    Attributes:
        base: the revision the write was computed from (updates: ``anchor.rev``);
            ``None`` for creates and deletes.
        rebase: recomputes the update on the current anchor when ``base`` is stale.
    """

    kind: WriteKind
    symbol: str
    anchor: Anchor | None = None
    merged_into: str | None = None
    base: int | None = None
    rebase: Rebase | None = None


@dataclass(slots=True)
class WriteBatch:
    """The writes of one frame (or one request), committed as one entry of the log.

    A batch is applied in order; a symbol may appear at most once.
    """

    writes: list[Write] = field(default_factory=list)
    partition: str = ""  # the perception partition of a frame's batch ("" for none)
    frame: float | None = None  # the frame's stamp: a partition's frames commit once, in order
    lease: Lease | None = None  # a partition lease this commit takes or renews

    def create(self, anchor: Anchor) -> WriteBatch:
        self.writes.append(Write(WriteKind.CREATE, anchor.symbol, anchor))
        return self

    def update(self, anchor: Anchor, *, rebase: Rebase | None = None) -> WriteBatch:
        """Replace the anchor by ``anchor``, a changed copy of revision ``anchor.rev``."""
        self.writes.append(
            Write(WriteKind.UPDATE, anchor.symbol, anchor, base=anchor.rev, rebase=rebase)
        )
        return self

    def delete(self, symbol: str, *, merged_into: str | None = None) -> WriteBatch:
        self.writes.append(Write(WriteKind.DELETE, symbol, None, merged_into))
        return self

    def __len__(self) -> int:
        return len(self.writes)

    def __bool__(self) -> bool:
        """Whether the batch has writes (a lease-only batch has none but still commits)."""
        return bool(self.writes)


@dataclass(frozen=True, slots=True)
class AnchorChange:
    """What a commit did to one anchor; carried by the ``/anchoring/anchors`` topic."""

    kind: ChangeKind
    symbol: str
    anchor: Anchor | None  # the new state; None when deleted
    t: float  # when the commit was made, seconds since the epoch
    merged_into: str | None = None

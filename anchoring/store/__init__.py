"""The anchor space: the working set of a process, its commit log, the MongoDB store."""

from anchoring.store.batch import AnchorChange, Rebase, Write, WriteBatch, WriteKind
from anchoring.store.index import (
    AnchorIndex,
    AnchorQuery,
    CategoryInfo,
    Field,
    VolumeStatistics,
)
from anchoring.store.log import Commit, CommitLog, Lease, MemoryLog, Op, OpKind
from anchoring.store.store import ANCHORS, COUNTERS, AnchorStore, StoreConfig
from anchoring.store.working_set import CommitStats, Hook, Listener, WorkingSet

__all__ = [
    "ANCHORS",
    "COUNTERS",
    "AnchorChange",
    "AnchorIndex",
    "AnchorQuery",
    "AnchorStore",
    "CategoryInfo",
    "Commit",
    "CommitLog",
    "CommitStats",
    "Field",
    "Hook",
    "Lease",
    "Listener",
    "MemoryLog",
    "Op",
    "OpKind",
    "Rebase",
    "StoreConfig",
    "VolumeStatistics",
    "WorkingSet",
    "Write",
    "WriteBatch",
    "WriteKind",
]

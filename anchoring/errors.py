"""The exception tree of the ``anchoring`` package.

Every error that leaves ``anchoring`` is an :class:`AnchoringError`; the server translates
these into wire replies in one place. Driver errors (pymongo) are caught at the store
boundary and re-raised as :class:`StoreError` subclasses with the driver error chained.
"""

from __future__ import annotations


class AnchoringError(Exception):
    """Base class of every error raised by the ``anchoring`` package."""


class InvalidAnchorError(AnchoringError, ValueError):
    """An anchor, description or attribute has a wrong type, shape or value."""


class StoreError(AnchoringError):
    """The anchor store failed."""


class StoreUnavailableError(StoreError):
    """The database cannot be reached (down, restarting, timed out).

    A write that raises this was not acknowledged.
    """


class StoreWriteError(StoreError):
    """The database refused a write (for example a unique-index violation)."""


class AnchorNotFoundError(AnchoringError, KeyError):
    """No anchor has the requested symbol."""

    def __init__(self, symbol: str) -> None:
        super().__init__(symbol)
        self.symbol = symbol

    def __str__(self) -> str:
        return f"no anchor with symbol {self.symbol!r}"


class DuplicateSymbolError(StoreWriteError):
    """An anchor with this symbol exists already."""

    def __init__(self, symbol: str) -> None:
        super().__init__(f"an anchor with symbol {symbol!r} exists already")
        self.symbol = symbol


class ConflictError(StoreWriteError):
    """A commit was based on an anchor revision that another commit has replaced.

    Raised instead of overwriting the newer state (optimistic concurrency): the caller
    reads the anchor again and retries, or gives up.
    """

    def __init__(self, symbol: str, expected: int, current: int) -> None:
        super().__init__(
            f"anchor {symbol!r} changed meanwhile (revision {current}, expected {expected}): "
            "read it again and retry"
        )
        self.symbol = symbol
        self.expected = expected
        self.current = current


class PartitionLeaseError(AnchoringError):
    """Another process holds the lease of a perception partition."""


class DuplicateFrameError(AnchoringError):
    """A frame of a partition that is no newer than one already anchored (a re-sent frame
    after a take-over, or frames out of order): anchoring it again would count it twice."""

    def __init__(self, partition: str, stamp: float) -> None:
        super().__init__(
            f"a frame of partition {partition!r} stamped {stamp} or later is anchored already"
        )
        self.partition = partition
        self.stamp = stamp


class DatabaseServerError(AnchoringError):
    """The embedded database server could not be built, started or stopped."""

"""Sorted keys kept in blocks: the ordered posting lists of the working-set index.

A plain sorted list costs a move of every later element on each insert, and re-sorting a
posting list after a write costs ``O(m log m)``: with 300k anchors behind one colour, a
perception stream would spend its time sorting. Here the keys live in blocks of at most
``2 * BLOCK`` sorted keys, with the largest key of each block beside them, so

* ``add`` / ``remove`` cost a bisection over the blocks and a move inside one block;
* reading from position ``start`` costs a walk over the block lengths (``m / BLOCK``
  additions) and then the keys read, so a page costs what the page holds, not the posting.

This is the layout of ``sortedcontainers.SortedList`` without its positional index tree,
which pages of find (offsets of a few hundred at most, in practice) do not need.
"""

from __future__ import annotations

from bisect import bisect_left, insort
from collections.abc import Iterable, Iterator
from itertools import chain, islice
from typing import Any, Final, Generic, TypeVar

K = TypeVar("K", bound=tuple[Any, ...])
"""A key: a tuple whose leading elements already make it unique (the rest is payload that
is never compared)."""

BLOCK: Final = 512


class SortedKeys(Generic[K]):
    """Unique keys in ascending order.

    Args:
        keys: the initial keys, in any order.
    """

    __slots__ = ("_blocks", "_len", "_maxes")

    def __init__(self, keys: Iterable[K] = ()) -> None:
        self._blocks: list[list[K]] = []
        self._maxes: list[K] = []
        self._len = 0
        self._fill(sorted(keys))

    @classmethod
    def from_sorted(cls, keys: list[K]) -> SortedKeys[K]:
        """Keys already in ascending order, without duplicates (not checked: the caller
        built them by one sort of the whole working set)."""
        out: SortedKeys[K] = cls()
        out._fill(keys)
        return out

    def _fill(self, ordered: list[K]) -> None:
        self._blocks = [ordered[i : i + BLOCK] for i in range(0, len(ordered), BLOCK)]
        self._maxes = [block[-1] for block in self._blocks]
        self._len = len(ordered)

    def __len__(self) -> int:
        return self._len

    def __bool__(self) -> bool:
        return self._len > 0

    def __iter__(self) -> Iterator[K]:
        return chain.from_iterable(self._blocks)

    def __contains__(self, key: object) -> bool:
        if not isinstance(key, tuple):
            return False
        i = bisect_left(self._maxes, key)
        if i == len(self._maxes):
            return False
        block = self._blocks[i]
        j = bisect_left(block, key)
        return block[j] == key

    def add(self, key: K) -> None:
        """Insert ``key`` (which must not be present)."""
        maxes = self._maxes
        if not maxes:
            self._blocks.append([key])
            maxes.append(key)
            self._len = 1
            return
        i = bisect_left(maxes, key)
        if i == len(maxes):
            i -= 1
            block = self._blocks[i]
            block.append(key)
            maxes[i] = key
        else:
            block = self._blocks[i]
            insort(block, key)
        self._len += 1
        if len(block) > 2 * BLOCK:
            self._blocks[i : i + 1] = [block[:BLOCK], block[BLOCK:]]
            maxes[i : i + 1] = [block[BLOCK - 1], block[-1]]

    def remove(self, key: K) -> None:
        """Delete ``key``.

        Raises:
            KeyError: ``key`` is not present.
        """
        maxes = self._maxes
        i = bisect_left(maxes, key)
        if i == len(maxes):
            raise KeyError(key)
        block = self._blocks[i]
        j = bisect_left(block, key)
        if block[j] != key:
            raise KeyError(key)
        del block[j]
        self._len -= 1
        if not block:
            del self._blocks[i]
            del maxes[i]
            return
        if j == len(block):
            maxes[i] = block[-1]
        if len(block) < BLOCK // 8 and len(self._blocks) > 1:
            self._join(i)

    def _join(self, i: int) -> None:
        """Merge the small block ``i`` into a neighbour (re-split if that grows too big),
        so that many removals do not leave many tiny blocks to walk over."""
        if i == len(self._blocks) - 1:
            i -= 1
        merged = self._blocks[i] + self._blocks[i + 1]
        if len(merged) > 2 * BLOCK:
            half = len(merged) // 2
            self._blocks[i : i + 2] = [merged[:half], merged[half:]]
            self._maxes[i : i + 2] = [merged[half - 1], merged[-1]]
        else:
            self._blocks[i : i + 2] = [merged]
            self._maxes[i : i + 2] = [merged[-1]]

    def iter_from(self, start: int) -> Iterator[K]:
        """The keys from position ``start`` (0 = the smallest) on."""
        if start <= 0:
            return iter(self)
        blocks = self._blocks
        for b, block in enumerate(blocks):
            if start < len(block):
                rest = islice(blocks, b + 1, None)  # not blocks[b + 1 :]: that copies the list
                return chain(islice(block, start, None), chain.from_iterable(rest))
            start -= len(block)
        return iter(())

    def slice(self, start: int, stop: int | None) -> list[K]:
        """The keys at positions ``start`` to ``stop`` (exclusive; ``None``: the end)."""
        if stop is not None and stop <= start:
            return []
        need = None if stop is None else stop - start
        out: list[K] = []
        # List slices of whole blocks: no Python-level step per key.
        for block in self._blocks:
            n = len(block)
            if start >= n:
                start -= n
                continue
            if need is None:
                out.extend(block[start:])
            else:
                part = block[start : start + need]
                out.extend(part)
                need -= len(part)
                if not need:
                    break
            start = 0
        return out

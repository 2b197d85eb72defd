"""The page of a conjunctive find: which ordered list to read, and how far.

Two ways give the first ``stop`` matches of a query in find order:

* **walk** the query's most selective posting list (in find order) and keep the keys whose
  cell is one of the query's: about ``stop * m / total`` keys read, for a posting of ``m``
  anchors of which ``total`` match (never more than ``m``);
* **merge** the matching cells' ordered members lazily (a heap of one head per cell):
  one step per cell to start, then about ``log2(cells)`` comparisons per key taken.

The cheaper one, by those estimates, is taken; either costs what the page and the cells
need, not what the matches number (``total`` and the cells come from the cell table). In a
large working set the keys are scattered in memory, so the estimates count keys touched.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Set
from itertools import islice
from typing import Final

from anchoring.store.cells import AnchorKey, Cell
from anchoring.store.sorted_keys import SortedKeys

# Relative costs, measured on CPython 3.11 with a million anchors: a key read and tested in a
# walk, a cell's head put on the heap, a comparison in the heap.
WALK_KEY: Final = 1.0
MERGE_CELL: Final = 4.0
MERGE_STEP: Final = 1.0


def page_keys(
    driver: SortedKeys[AnchorKey],
    cells: Set[Cell],
    *,
    total: int,
    start: int,
    stop: int | None,
) -> list[AnchorKey]:
    """The keys of matches ``start`` to ``stop`` (``None``: all) of a query, in order.

    Args:
        driver: a posting list in find order that holds every match (the smallest one of
            the query's constraints).
        cells: the query's matching cells (non-empty), which hold ``total`` anchors.
        total: how many anchors match.
        start: the offset of the page.
        stop: the end of the page (exclusive), or ``None`` for all matches.
    """
    want = total if stop is None else min(stop, total)
    if start >= want:
        return []
    if len(cells) == 1:
        return next(iter(cells)).members.slice(start, want)
    m = len(driver)
    if m == total:
        return driver.slice(start, want)
    walk = WALK_KEY * min(m, want * m / total)
    merge = MERGE_CELL * len(cells) + MERGE_STEP * want * math.log2(len(cells))
    if walk <= merge:
        return _walk(driver, cells, start, want)
    return _merge(cells, start, want)


def _walk(
    driver: SortedKeys[AnchorKey], cells: Set[Cell], start: int, want: int
) -> list[AnchorKey]:
    out: list[AnchorKey] = []
    for key in driver:
        if key[2] in cells:
            out.append(key)
            if len(out) == want:
                break
    return out[start:]


def _merge(cells: Set[Cell], start: int, want: int) -> list[AnchorKey]:
    return list(islice(heapq.merge(*(cell.members for cell in cells)), start, want))

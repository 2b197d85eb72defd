"""The page of a conjunctive find: which ordered list to read, and how far.

Two ways give the first ``stop`` matches of a query in find order:

* **walk** the query's most selective posting list (in find order) and keep the keys whose
  cell matches: about ``stop * m / total`` keys read, for a posting of ``m`` anchors of
  which ``total`` match (never more than ``m``);
* **merge** the matching cells: the first ``stop`` keys of each cell, sorted together:
  about one slice per cell plus a sort of what they hold.

The cheaper one, by those estimates, is taken; either costs what the page and the cells
need, not what the matches number (``total`` and the cells come from the cell table).
"""

from __future__ import annotations

from collections.abc import Mapping, Set
from typing import Final

from anchoring.store.cells import Cell
from anchoring.store.sorted_keys import SortedKeys, SortKey

# Relative costs, measured on CPython 3.11: a key read and tested in a walk, a cell sliced
# in a merge, a key sorted in a merge.
WALK_KEY: Final = 1.0
MERGE_CELL: Final = 12.0
MERGE_KEY: Final = 0.6


def page_keys(
    driver: SortedKeys,
    cells: Set[Cell],
    cell_of: Mapping[str, Cell],
    *,
    total: int,
    start: int,
    stop: int | None,
) -> list[SortKey]:
    """The keys of matches ``start`` to ``stop`` (``None``: all) of a query, in order.

    Args:
        driver: a posting list in find order that holds every match (the smallest one of
            the query's constraints).
        cells: the query's matching cells (non-empty), which hold ``total`` anchors.
        cell_of: each anchor's cell, by symbol.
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
    held = sum(min(want, cell.size) for cell in cells) if len(cells) < 64 else total
    merge = MERGE_CELL * len(cells) + MERGE_KEY * min(held, len(cells) * want)
    if walk <= merge:
        return _walk(driver, cells, cell_of, start, want)
    return _merge(cells, start, want)


def _walk(
    driver: SortedKeys, cells: Set[Cell], cell_of: Mapping[str, Cell], start: int, want: int
) -> list[SortKey]:
    out: list[SortKey] = []
    for key in driver:
        if cell_of[key[1]] in cells:
            out.append(key)
            if len(out) == want:
                break
    return out[start:]


def _merge(cells: Set[Cell], start: int, want: int) -> list[SortKey]:
    keys: list[SortKey] = []
    for cell in cells:
        keys.extend(cell.members.slice(0, want))
    keys.sort()
    return keys[start:want]

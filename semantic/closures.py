"""Shortest paths from one synset to every category present, in one vectorised step.

Eq. 6.1 needs ``len``, the number of is-a edges on the shortest path between two synsets
through a common ancestor: ``len(q, c) = min over common ancestors a of d(q, a) + d(c, a)``
(NLTK's ``shortest_path_distance``). Ranking asks it for a requested sense against every
category present. :class:`CategoryClosures` keeps, per set of categories present, each
category's hypernym closure with its distances as one matrix ``D[category, ancestor]``
(built once per set, from the categories' records: the ontology the anchor space keeps in
MongoDB). A query then reads the query synset's own closure (a dozen ancestors, from its
record) and computes ``min_a (D[:, a] + d(q, a))`` for all categories at once: some
microseconds, whatever the number of categories, and no WordNet access.

:class:`ScalarClosures` answers the same questions one category at a time with
:func:`semantic.similarity.path_length`, the computation ranking used before; tests hold
the two to the same answers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Final, Protocol

import numpy as np
import numpy.typing as npt

from semantic.concepts import SynsetRecord
from semantic.similarity import path_length

IntArray = npt.NDArray[np.int32]
FloatArray = npt.NDArray[np.float64]

UNCONNECTED: Final = -1
_FAR: Final = np.int32(1 << 20)  # "not an ancestor": far above any WordNet path (< 40)


class Closures(Protocol):
    """Distances between synsets and the categories present (rows in ``present`` order).

    ``has_record[i]`` says whether category ``i`` has a record; rows without one answer
    :data:`UNCONNECTED`.
    """

    @property
    def has_record(self) -> npt.NDArray[np.bool_]: ...

    def lengths(self, sense: SynsetRecord) -> IntArray:
        """Path length from ``sense`` to each category, :data:`UNCONNECTED` if none."""
        ...

    def depth_below(self, node: str) -> IntArray:
        """Hypernym distance from each category up to ``node``, :data:`UNCONNECTED` where
        ``node`` is not an ancestor of (or equal to) the category."""
        ...

    def nearest(self, nodes: Sequence[str]) -> tuple[IntArray, IntArray]:
        """Per category the smallest :meth:`depth_below` over ``nodes`` and the index of
        the node giving it (the first of equal ones); both -1 where none is an ancestor."""
        ...


class CategoryClosures:
    """The hypernym closures of the categories present as one distance matrix."""

    def __init__(self, synsets: Sequence[str], records: Mapping[str, SynsetRecord]) -> None:
        """``synsets``: the synset of each category present, in order."""
        rows = [records.get(s) for s in synsets]
        columns: dict[str, int] = {}
        for record in rows:
            if record is not None:
                for node in record.distances():
                    columns.setdefault(node, len(columns))
        matrix = np.full((len(rows), max(1, len(columns))), _FAR, dtype=np.int32)
        for i, record in enumerate(rows):
            if record is not None:
                dist = record.distances()
                matrix[i, [columns[n] for n in dist]] = list(dist.values())
        self._columns = columns
        self._matrix = matrix
        self._has_record = np.array([r is not None for r in rows], dtype=np.bool_)
        self._pos = np.array([r.pos if r is not None else "" for r in rows], dtype="<U1")
        self.queries = 0  # lengths() and depth_below() calls, for the tests' counters

    @property
    def has_record(self) -> npt.NDArray[np.bool_]:
        return self._has_record

    def __len__(self) -> int:
        return len(self._has_record)

    def lengths(self, sense: SynsetRecord) -> IntArray:
        self.queries += 1
        dist = sense.distances()
        cols = [self._columns[n] for n in dist if n in self._columns]
        if not cols:
            return np.full(len(self), UNCONNECTED, dtype=np.int32)
        ups = np.array([dist[n] for n in dist if n in self._columns], dtype=np.int32)
        best = (self._matrix[:, cols] + ups).min(axis=1)
        # path_length: different parts of speech are never connected (verbs share only
        # the simulated root among themselves).
        connected = (best < _FAR) & (self._pos == sense.pos)
        return np.where(connected, best, UNCONNECTED).astype(np.int32)

    def depth_below(self, node: str) -> IntArray:
        self.queries += 1
        col = self._columns.get(node)
        if col is None:
            return np.full(len(self), UNCONNECTED, dtype=np.int32)
        values = self._matrix[:, col]
        return np.where(values < _FAR, values, UNCONNECTED).astype(np.int32)

    def nearest(self, nodes: Sequence[str]) -> tuple[IntArray, IntArray]:
        self.queries += len(nodes)
        present = [
            (k, col) for k, node in enumerate(nodes) if (col := self._columns.get(node)) is not None
        ]
        if not present:
            missing = np.full(len(self), -1, dtype=np.int32)
            return missing, missing.copy()
        block = self._matrix[:, [col for _, col in present]]
        local = block.argmin(axis=1)  # the first minimum: nodes keep their order
        best = block[np.arange(len(self)), local]
        found = best < _FAR
        which = np.array([k for k, _ in present], dtype=np.int32)[local]
        return (
            np.where(found, best, UNCONNECTED).astype(np.int32),
            np.where(found, which, -1).astype(np.int32),
        )


class ScalarClosures:
    """The same answers, one category at a time from the records' distance maps (the
    ranking's computation before issue 12; the reference the matrix is tested against)."""

    def __init__(self, synsets: Sequence[str], records: Mapping[str, SynsetRecord]) -> None:
        self._rows = [records.get(s) for s in synsets]
        self._has_record = np.array([r is not None for r in self._rows], dtype=np.bool_)
        self.queries = 0

    @property
    def has_record(self) -> npt.NDArray[np.bool_]:
        return self._has_record

    def lengths(self, sense: SynsetRecord) -> IntArray:
        self.queries += 1
        out = []
        for record in self._rows:
            length = path_length(sense, record) if record is not None else None
            out.append(UNCONNECTED if length is None else length)
        return np.array(out, dtype=np.int32)

    def depth_below(self, node: str) -> IntArray:
        self.queries += 1
        out = []
        for record in self._rows:
            d = record.distances().get(node) if record is not None else None
            out.append(UNCONNECTED if d is None else d)
        return np.array(out, dtype=np.int32)

    def nearest(self, nodes: Sequence[str]) -> tuple[IntArray, IntArray]:
        # ranking._subsumed_by before issue 12: per category, the first node at the
        # smallest distance.
        depths, which = [], []
        for record in self._rows:
            dist = record.distances() if record is not None else {}
            best_d, best_k = None, -1
            for k, node in enumerate(nodes):
                d = dist.get(node)
                if d is not None and (best_d is None or d < best_d):
                    best_d, best_k = d, k
            depths.append(UNCONNECTED if best_d is None else best_d)
            which.append(best_k)
        self.queries += len(nodes)
        return np.array(depths, dtype=np.int32), np.array(which, dtype=np.int32)


def similarities(lengths: IntArray) -> FloatArray:
    """Eq. 6.1 ``1 / (len + 1)`` per category; 0.0 where unconnected."""
    return np.where(lengths >= 0, 1.0 / (np.maximum(lengths, 0).astype(np.float64) + 1.0), 0.0)


def closest(closures: Closures, senses: Sequence[SynsetRecord]) -> tuple[FloatArray, IntArray]:
    """Per category the best Eq. 6.1 score over ``senses`` and which sense gives it (the
    first of equal ones; -1 when every score is 0) — ``ranking._closest`` for all rows."""
    n = len(closures.has_record)
    if not senses:
        return np.zeros(n), np.full(n, -1, dtype=np.int32)
    scores = np.stack([similarities(closures.lengths(s)) for s in senses])
    which = scores.argmax(axis=0).astype(np.int32)  # the first maximum, as `score > best`
    best = scores.max(axis=0)
    return best, np.where(best > 0.0, which, -1).astype(np.int32)


def nearest_ancestor(closures: Closures, nodes: Sequence[str]) -> tuple[IntArray, IntArray]:
    """Per category the smallest hypernym distance up to any of ``nodes`` and which node
    (the first of equal ones; -1 where none is an ancestor)."""
    return closures.nearest(nodes)

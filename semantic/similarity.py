"""Shortest-path similarity and lowest common ancestors over stored hypernym paths.

Eq. 6.1 (Persson 2019): ``y = 1 / (len + 1)`` where ``len`` is the number of is-a edges on
the shortest path between two synsets through a common ancestor — what NLTK's
``path_similarity`` computes, here from the distance maps of
:class:`~semantic.concepts.SynsetRecord` (no WordNet access), once per category.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence

from semantic.concepts import VERB_ROOT, SynsetRecord


class Depths(Mapping[str, int]):
    """``name -> depth`` read through from records (no copy of a map that grows with the
    ontology: building one per request cost O(records))."""

    def __init__(self, records: Mapping[str, SynsetRecord]) -> None:
        self._records = records

    def __getitem__(self, name: str) -> int:
        return self._records[name].depth

    def __iter__(self) -> Iterator[str]:
        return iter(self._records)

    def __len__(self) -> int:
        return len(self._records)


def path_length(a: SynsetRecord, b: SynsetRecord) -> int | None:
    """Edges on the shortest hypernym path between ``a`` and ``b``; ``None`` if unconnected
    (different parts of speech)."""
    if a.name == b.name:
        return 0
    if a.pos != b.pos:
        return None
    da, db = a.distances(), b.distances()
    if len(da) > len(db):
        da, db = db, da
    best: int | None = None
    for node, d in da.items():
        other = db.get(node)
        if other is not None and (best is None or d + other < best):
            best = d + other
    return best


def path_similarity(a: SynsetRecord, b: SynsetRecord) -> float:
    """Eq. 6.1 ``1 / (len + 1)``; 0.0 when the synsets are not connected."""
    length = path_length(a, b)
    return 0.0 if length is None else 1.0 / (length + 1)


def subsumes(ancestor: str, record: SynsetRecord) -> bool:
    """Whether ``ancestor`` is on a hypernym path of ``record`` (or is ``record``)."""
    return ancestor in record.distances()


def lowest_common_ancestors(
    records: Sequence[SynsetRecord], depth_of: Mapping[str, int] | None = None
) -> list[str]:
    """The common ancestors of every record, lowest first.

    *Lowest* is closest to the records: the smallest largest hypernym distance from any of
    them, then the smallest sum, then the deepest (``depth_of``, min depths), then the name.
    """
    if not records:
        return []
    common = set(records[0].distances())
    for record in records[1:]:
        common &= record.distances().keys()
        if not common:
            return []
    common.discard(VERB_ROOT)
    depths = depth_of or {}

    def key(node: str) -> tuple[int, int, int, str]:
        d = [r.distances()[node] for r in records]
        return (max(d), sum(d), -depths.get(node, 0), node)

    return sorted(common, key=key)


def best_pair(
    left: Iterable[SynsetRecord], right: Iterable[SynsetRecord]
) -> tuple[SynsetRecord, SynsetRecord, float] | None:
    """The pair of senses with the highest path similarity (first senses win ties)."""
    right = list(right)
    best: tuple[SynsetRecord, SynsetRecord, float] | None = None
    for a in left:
        for b in right:
            score = path_similarity(a, b)
            if best is None or score > best[2]:
                best = (a, b, score)
    return best

"""The recent anchors of each category stay true under writes without scanning again."""

from __future__ import annotations

import random

import pytest

from anchoring.model import Anchor, ChangeKind
from anchoring.sim.grocery import generate_anchors
from anchoring.store.batch import AnchorChange
from anchoring.store.index import AnchorIndex
from semantic.anchors import AnchorView


def _apply(index: AnchorIndex, view: AnchorView, changes: list[AnchorChange]) -> None:
    for change in changes:
        if change.anchor is None:
            index.remove(change.symbol)
        else:
            index.put(change.anchor)
    view.on_changes(changes)


def _writes(rng: random.Random, index: AnchorIndex, clock: float) -> list[AnchorChange]:
    """A frame's worth of writes: anchors seen again (most), a few made older, moved to
    another category, deleted, or created."""
    anchors = list(index)
    changes = []
    for _ in range(rng.randint(1, 6)):
        anchor = rng.choice(anchors)
        roll = rng.random()
        if roll < 0.6:
            new: Anchor | None = anchor.replace(last_seen=clock + rng.random())
        elif roll < 0.7:
            new = anchor.replace(last_seen=anchor.last_seen - 1000.0)
        elif roll < 0.8:
            other = rng.choice(anchors)
            new = anchor.replace(category=other.category, synset=other.synset)
        elif roll < 0.9:
            new = None
        else:
            new = anchor.replace(symbol=f"{anchor.category}-{rng.randint(10**6, 10**7)}",
                                 last_seen=clock)  # fmt: skip
        if new is None:
            changes.append(AnchorChange(ChangeKind.DELETED, anchor.symbol, None, clock))
        else:
            kind = ChangeKind.CREATED if new.symbol != anchor.symbol else ChangeKind.UPDATED
            changes.append(AnchorChange(kind, new.symbol, new, clock))
    return changes


@pytest.mark.parametrize(("depth", "seed"), [(5, 0), (20, 1), (100, 2)])
def test_recent_lists_equal_a_fresh_scan_after_writes(depth: int, seed: int) -> None:
    rng = random.Random(seed)
    index = AnchorIndex()
    index.put_many(generate_anchors(1500, seed=seed))
    view = AnchorView(lambda: index, depth=depth)
    categories = sorted({a.category for a in index})
    for category in categories:
        view.recent(category, depth)
    built = view.scanned
    clock = max(a.last_seen for a in index) + 1.0
    for step in range(400):
        _apply(index, view, _writes(rng, index, clock + step))
        if step % 25 == 0:
            fresh = AnchorView(lambda: index, depth=depth)
            for category in categories:
                count = rng.randint(1, depth)
                assert [a.symbol for a in view.recent(category, count)] == [
                    a.symbol for a in fresh.recent(category, count)
                ], (category, step)
    # Far fewer anchors scanned than rebuilding the lists after every write would need.
    assert view.scanned - built < built


def test_an_anchor_seen_again_moves_to_the_front_without_a_scan() -> None:
    index = AnchorIndex()
    index.put_many(generate_anchors(800, seed=4))
    view = AnchorView(lambda: index, depth=10)
    category = max({a.category for a in index}, key=lambda c: len(view.recent(c, 10)))
    oldest = min((a for a in index if a.category == category), key=lambda a: a.last_seen)
    scanned = view.scanned
    seen = oldest.replace(last_seen=max(a.last_seen for a in index) + 5.0)
    _apply(index, view, [AnchorChange(ChangeKind.UPDATED, seen.symbol, seen, seen.last_seen)])
    assert view.recent(category, 3)[0].symbol == seen.symbol
    assert view.scanned == scanned

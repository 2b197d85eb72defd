"""Find over the index equals a straightforward reference, over random spaces and writes.

The reference filters every anchor, sorts the matches by (most recently seen, symbol) and
slices the page: what find promised before the index learned cells and ordered postings.
"""

from __future__ import annotations

import random
from collections import Counter
from collections.abc import Callable, Iterable

import pytest

from anchoring.model import Anchor, AnchorState
from anchoring.store import AnchorIndex, AnchorQuery, Field
from anchoring.store.sorted_keys import BLOCK, SortedKeys

CATEGORIES = ("mug", "milk", "apple", "cereal_box", "knife")
COLORS = ("red", "white", "blue", "green")
SIZES = ("small", "medium", "large")
PLACES = {"shelf": "kitchen", "fridge": "kitchen", "desk": "office"}
PATHS = {
    "mug": ("container.n.01", "artifact.n.01"),
    "milk": ("dairy_product.n.01", "food.n.01"),
    "apple": ("fruit.n.01", "food.n.01"),
    "cereal_box": ("container.n.01", "food.n.01"),
    "knife": (),
}
FIELD_OF = {
    Field.CATEGORY: "category",
    Field.SYNSET: "synset",
    Field.COLOR: "color",
    Field.SIZE: "size",
    Field.LOCATION: "location",
    Field.ROOM: "room",
}


def _values(anchor: Anchor, field_: Field) -> tuple[str, ...]:
    if field_ is Field.HYPERNYM:
        return tuple(dict.fromkeys(anchor.hypernyms))
    if field_ is Field.STATE:
        return (anchor.state.value,)
    return (str(getattr(anchor, FIELD_OF[field_])),)


def _matches(anchors: Iterable[Anchor], query: AnchorQuery) -> list[Anchor]:
    found = [a for a in anchors if all(v in _values(a, f) for f, v in query.constraints())]
    return sorted(found, key=lambda a: (-a.last_seen, a.symbol))


def reference_search(anchors: Iterable[Anchor], query: AnchorQuery) -> tuple[list[str], int]:
    matches = _matches(anchors, query)
    stop = None if query.limit is None else query.offset + query.limit
    return [a.symbol for a in matches[query.offset : stop]], len(matches)


def reference_facet(anchors: Iterable[Anchor], query: AnchorQuery, field_: Field) -> dict[str, int]:
    counts = Counter(v for a in _matches(anchors, query) for v in _values(a, field_))
    return dict(sorted(counts.items(), key=lambda vn: (-vn[1], vn[0])))


class RandomSpace:
    """Random anchors and writes on small vocabularies, so that queries intersect."""

    def __init__(self, seed: int, make_anchor: Callable[..., Anchor]) -> None:
        self.rng = random.Random(seed)
        self.make_anchor = make_anchor
        self.numbers = 0

    def anchor(self, symbol: str | None = None) -> Anchor:
        rng = self.rng
        if symbol is None:
            self.numbers += 1
            symbol = f"{rng.choice(CATEGORIES)}-{self.numbers}"
        category = symbol.rpartition("-")[0]
        place = rng.choice(list(PLACES))
        hypernyms = PATHS[category]
        if hypernyms and rng.random() < 0.05:  # an anchor whose path differs from its class's
            hypernyms = hypernyms[:1]
        return self.make_anchor(
            symbol,
            color=rng.choice(COLORS),
            size=rng.choice(SIZES),
            location=place,
            room=PLACES[place],
            state=rng.choice(list(AnchorState)),
            hypernyms=hypernyms,
            t=float(rng.randrange(200)),  # few distinct times: ties ordered by symbol
        )

    def changed(self, anchor: Anchor) -> Anchor:
        """A write of an existing anchor: it is seen again, changes a field, or both."""
        rng = self.rng
        kind = rng.randrange(4)
        if kind == 0:
            return anchor.replace(last_seen=anchor.last_seen + rng.randrange(1, 50))
        if kind == 1:
            return anchor.replace(color=rng.choice(COLORS))
        if kind == 2:
            return anchor.replace(state=rng.choice(list(AnchorState)))
        fresh = self.anchor(anchor.symbol)
        return fresh.replace(merged=anchor.merged)

    def query(self) -> AnchorQuery:
        rng = self.rng
        fields: dict[str, str] = {}
        if rng.random() < 0.5:
            fields["category"] = rng.choice(CATEGORIES)
        if rng.random() < 0.1:
            fields["synset"] = f"{rng.choice(CATEGORIES)}.n.01"
        if rng.random() < 0.5:
            fields["color"] = rng.choice(COLORS)
        if rng.random() < 0.4:
            fields["size"] = rng.choice(SIZES)
        if rng.random() < 0.3:
            fields["location"] = rng.choice(list(PLACES))
        if rng.random() < 0.15:
            fields["room"] = rng.choice(["kitchen", "office", "garage"])
        if rng.random() < 0.25:
            fields["state"] = rng.choice(list(AnchorState)).value
        if rng.random() < 0.2:
            fields["hypernym"] = rng.choice(["food.n.01", "container.n.01", "fruit.n.01"])
        limit = rng.choice([None, 1, 2, 5, 10, 50, 400])
        offset = rng.choice([0, 0, 0, 1, 3, 20, 300, 5000])
        return AnchorQuery(**fields, limit=limit, offset=offset)


def _assert_same(index: AnchorIndex, anchors: list[Anchor], query: AnchorQuery) -> None:
    page, total = index.search(query)
    assert ([a.symbol for a in page], total) == reference_search(anchors, query), query
    assert index.count(query) == total
    assert index.symbols(query) == {a.symbol for a in _matches(anchors, query)}
    field_ = random.Random(hash(query)).choice(list(Field))
    assert index.facet(query, field_) == reference_facet(anchors, query, field_), (query, field_)


@pytest.mark.parametrize(
    ("seed", "size", "steps"), [(0, 60, 12), (1, 300, 12), (2, 1500, 4), (3, 3 * BLOCK + 7, 4)]
)
def test_find_equals_the_reference_through_random_writes(
    seed: int, size: int, steps: int, make_anchor: Callable[..., Anchor]
) -> None:
    space = RandomSpace(seed, make_anchor)
    index = AnchorIndex()
    index.put_many(space.anchor() for _ in range(size))  # the bulk load
    for step in range(steps):
        for _ in range(size // 4 + 5):
            live = list(index)
            roll = space.rng.random()
            if roll < 0.5 and live:
                index.put(space.changed(space.rng.choice(live)))
            elif roll < 0.6 and len(live) > 1:
                gone, keeper = space.rng.sample(live, 2)
                index.remove(gone.symbol, merged_into=keeper.symbol)
            elif roll < 0.7 and live:
                index.remove(space.rng.choice(live).symbol)
            else:
                index.put(space.anchor())
        anchors = list(index)
        for _ in range(60):
            _assert_same(index, anchors, space.query())
        assert index.facet(AnchorQuery(), Field.COLOR) == reference_facet(
            anchors, AnchorQuery(), Field.COLOR
        ), step
        # A working set loaded at once (a restart) answers like the one written in steps.
        reloaded = AnchorIndex()
        reloaded.put_many(anchors)
        for _ in range(20):
            query = space.query()
            assert reloaded.search(query) == index.search(query), query


def test_a_write_during_a_bulk_load_and_a_read_inside_it(
    make_anchor: Callable[..., Anchor],
) -> None:
    space = RandomSpace(9, make_anchor)
    index = AnchorIndex()
    with index.bulk():
        for _ in range(200):
            index.put(space.anchor())
        first = next(iter(index))
        index.put(space.changed(first))
        index.remove(next(iter(index)).symbol)
        query = AnchorQuery(color="red", limit=5)
        assert index.search(query)[1] == reference_search(list(index), query)[1]
        index.put(space.anchor())
    anchors = list(index)
    for _ in range(100):
        _assert_same(index, anchors, space.query())


@pytest.mark.parametrize("seed", range(3))
def test_sorted_keys_equal_a_sorted_list(seed: int) -> None:
    rng = random.Random(seed)
    keys = SortedKeys()
    mirror: set[tuple[float, str]] = set()
    for step in range(8 * BLOCK):
        if mirror and rng.random() < 0.45:
            key = rng.choice(sorted(mirror)) if step % 50 == 0 else mirror.pop()
            mirror.discard(key)
            keys.remove(key)
        else:
            key = (float(rng.randrange(-300, 0)), f"x-{rng.randrange(10**6)}")
            if key in mirror:
                continue
            mirror.add(key)
            keys.add(key)
        if step % 97 == 0:
            ordered = sorted(mirror)
            assert list(keys) == ordered
            assert len(keys) == len(ordered)
            start = rng.randrange(len(ordered) + 2)
            stop = rng.choice([None, start + rng.randrange(40)])
            assert keys.slice(start, stop) == ordered[start:stop]
    with pytest.raises(KeyError):
        keys.remove((1.0, "never-added"))
    assert list(SortedKeys(mirror)) == sorted(mirror)

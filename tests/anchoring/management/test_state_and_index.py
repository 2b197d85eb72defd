"""Acquire / re-acquire rules and the matching index (pure logic on real anchors)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from anchoring.management import MatchIndex, MatchState, acquire, reacquire
from anchoring.management.state import anchor_classes
from anchoring.model import AnchorState, ChangeKind, Description
from anchoring.perception.percept import PerceptAttributes
from anchoring.store import AnchorChange


def test_acquire_makes_an_anchor_from_the_percept(
    percept: Callable[..., PerceptAttributes],
) -> None:
    p = percept("coffee_mug", (0.1, 0.2, 0.8), top=[("coffee_mug", 0.7), ("cup", 0.2)])
    a = acquire("coffee_mug-3", p, 100.0, color="red", size="small", history_limit=8)
    assert (a.symbol, a.category, a.synset, a.color, a.size) == (
        "coffee_mug-3",
        "coffee_mug",
        "coffee_mug.n.01",
        "red",
        "small",
    )
    assert a.created == a.last_seen == 100.0
    assert a.position == p.position
    assert [o.t for o in a.history] == [100.0]
    assert MatchState.of(a).classes == {"coffee_mug": 0.7, "cup": 0.2}


def test_reacquire_appends_history_and_accumulates_static_attributes(
    percept: Callable[..., PerceptAttributes],
) -> None:
    a = acquire(
        "cup-1",
        percept("cup", top=[("cup", 0.6)]),
        0.0,
        color="blue",
        size="small",
        history_limit=3,
    )
    for k in range(1, 6):
        top = [("coffee_mug", 0.9)] if k % 2 else [("cup", 0.8)]
        p = percept("cup", (0.01 * k, 0.0, 0.8), top=top, spread=0.05 * k)
        a = reacquire(a, p, float(k), color="blue", size="small", history_limit=3, memory=20)
    assert [o.t for o in a.history] == [3.0, 4.0, 5.0]  # trimmed to the limit, in time order
    assert a.position == (0.05, 0.0, 0.8)
    assert a.last_seen == 5.0
    assert a.state is AnchorState.OBSERVED
    state = MatchState.of(a)
    assert state.n == 6
    # cup: (0.6 + 0.8 + 0.8) / 6, coffee_mug: 3 * 0.9 / 6
    assert state.classes["cup"] == pytest.approx(2.2 / 6, abs=1e-6)
    assert state.classes["coffee_mug"] == pytest.approx(2.7 / 6, abs=1e-6)
    assert a.category == "coffee_mug"
    assert a.symbol == "cup-1"
    assert a.color_histogram is not None
    assert a.color_histogram.sum() == pytest.approx(1.0)


def test_match_state_is_a_typed_field(percept: Callable[..., PerceptAttributes]) -> None:
    a = acquire("cup-1", percept("cup"), 0.0, color="blue", size="small", history_limit=3)
    assert a.matching is not None
    assert not a.extra  # the user's, not anchoring's
    assert MatchState.of(a) is a.matching
    assert anchor_classes(a) == a.matching.classes
    b = reacquire(a, percept("cup"), 1.0, color="red", size="small", history_limit=3)
    assert b.matching is not None
    assert b.matching.n == 2
    assert b.matching.colors == {"blue": 0.9, "red": 1.0}


def test_an_anchor_without_match_state_falls_back_to_its_model_fields(
    percept: Callable[..., PerceptAttributes],
) -> None:
    a = acquire("cup-1", percept("cup"), 0.0, color="blue", size="small", history_limit=3)
    imported = a.replace(matching=None, class_probability=0.4)
    assert MatchState.of(imported) == MatchState(
        1, {"cup": 0.4}, {"cup": a.synset}, {"blue": 1.0}, {"small": 1.0}
    )
    assert anchor_classes(imported) == {"cup": 0.4}
    again = reacquire(imported, percept("cup"), 1.0, color="blue", size="small", history_limit=3)
    assert again.matching is not None
    assert again.matching.n == 2


@pytest.fixture
def anchors(percept: Callable[..., PerceptAttributes]) -> list:
    out = []
    for i in range(40):  # a row of identical mugs 10 cm apart
        p = percept("coffee_mug", (0.1 * i, 0.0, 0.8))
        out.append(
            acquire(f"coffee_mug-{i + 1}", p, 0.0, color="red", size="small", history_limit=4)
        )
    out.append(
        acquire(
            "cup-1",
            percept("cup", (0.05, 0.0, 0.8), color="blue"),
            0.0,
            color="blue",
            size="small",
            history_limit=4,
        )
    )
    return out


def test_look_alikes_come_nearest_first(anchors: list) -> None:
    index = MatchIndex(cell=0.25)
    index.put_many(anchors)
    desc = Description("coffee_mug", "red", "small")
    assert index.count(desc) == 40
    out: list[str] = []
    index.look_alikes(desc, (2.0, 0.0, 0.8), 6, out, set())
    xs = sorted(float(a.position[0]) for a in anchors if a.symbol in out)
    assert len(out) == 6
    assert all(abs(x - 2.0) <= 0.5 for x in xs)
    assert index.descriptions("coffee_mug") == [desc]


def test_neighbours_whatever_the_description(anchors: list) -> None:
    index = MatchIndex()
    index.put_many(anchors)
    out: list[str] = []
    index.neighbours((0.05, 0.0, 0.8), 0, 10, out, set())
    assert "cup-1" in out


def test_index_follows_store_changes(anchors: list) -> None:
    index = MatchIndex()
    index.put_many(anchors)
    moved = anchors[0].replace(position=(5.0, 5.0, 0.8), color="green")
    index.apply(
        [
            AnchorChange(ChangeKind.UPDATED, moved.symbol, moved, 1.0),
            AnchorChange(ChangeKind.DELETED, "cup-1", None, 1.0),
        ]
    )
    assert index.count(Description("coffee_mug", "red", "small")) == 39
    out: list[str] = []
    index.look_alikes(Description("coffee_mug", "green", "small"), (5, 5, 0.8), 5, out, set())
    assert out == [moved.symbol]
    out = []
    index.neighbours((0.05, 0.0, 0.8), 0, 10, out, set())
    assert "cup-1" not in out
    assert len(index) == 40
    assert index.classes(moved) == {"coffee_mug": 0.8, "cup": pytest.approx(0.1)}
    assert np.isfinite(list(index.classes(anchors[1]).values())).all()

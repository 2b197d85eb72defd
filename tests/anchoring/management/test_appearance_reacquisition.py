"""Re-acquisition by appearance alone: which refused pairs a percept may still take."""

from __future__ import annotations

import math

import numpy as np
import pytest

from anchoring.management.appearance import alternatives, by_appearance, heals
from anchoring.management.matcher import MatchConfig


def _time(dt_s: float) -> float:
    return 2.0 / (1.0 + math.exp(min(dt_s, 700.0)))  # Eq 4.5 with τ = 1 s


def _row(
    look: float = 0.9, *, dt_s: float = 3.0, d_m: float = 0.5, cls: float | None = None
) -> list[float]:
    # columns: class, colour, position, size, time, f-sum
    return [look if cls is None else cls, look, math.exp(-d_m), look, _time(dt_s), look]


def _rescue(rows: list[list[float]], matched: bool = False) -> list[tuple[int, int]]:
    p = np.zeros(len(rows), dtype=np.intp)
    slots = np.arange(len(rows), dtype=np.int32)
    found = by_appearance(
        np.array([matched]), [(p, slots, np.array(rows, dtype=np.float64))], MatchConfig()
    )
    return [] if found is None else list(zip(found[0].tolist(), found[1].tolist(), strict=True))


@pytest.mark.parametrize(
    ("rows", "expected"),
    [
        pytest.param([_row()], [(0, 0)], id="left the view 3 s ago, 0.5 m away: taken"),
        pytest.param([_row(0.3), _row()], [(0, 1)], id="the one that looks like it"),
        pytest.param([_row(), _row(0.85)], [], id="a look-alike: ambiguous, acquire"),
        pytest.param([_row(dt_s=0.2)], [], id="seen a frame ago: not gone"),
        pytest.param([_row(dt_s=86_400.0)], [], id="unseen for a day: not just moved"),
        pytest.param([_row(d_m=3.0)], [], id="3 m away: too far"),
        pytest.param([_row(0.45)], [], id="does not look alike enough"),
        pytest.param([_row(cls=0.05)], [(0, 0)], id="named after a wrong CNN guess: taken"),
        pytest.param(
            [_row(cls=0.05), _row(0.9, cls=0.95)], [], id="the class does not break a tie"
        ),
    ],
)
def test_which_anchor_a_percept_takesby_appearance(
    rows: list[list[float]], expected: list[tuple[int, int]]
) -> None:
    assert _rescue(rows) == expected


def test_a_percept_the_model_matched_is_left_alone() -> None:
    assert _rescue([_row()], matched=True) == []


def _alts(
    rows: list[list[float]], percepts: list[int], chosen: dict[int, int]
) -> dict[int, list[int]]:
    p = np.array(percepts, dtype=np.intp)
    slots = np.arange(len(rows), dtype=np.int32)
    return alternatives(
        max(percepts) + 1, [(p, slots, np.array(rows, dtype=np.float64))], chosen, MatchConfig()
    )


@pytest.mark.parametrize(
    ("rows", "percepts", "chosen", "expected"),
    [
        pytest.param(
            [_row(dt_s=0.2), _row(dt_s=0.2)], [0, 0], {0: 0}, {},
            id="re-acquired an anchor seen a frame ago: settled, whatever looks alike",
        ),
        pytest.param(
            [_row(), _row()], [0, 0], {0: 0}, {0: [1]},
            id="back after an absence, and a look-alike: either",
        ),
        pytest.param(
            [_row(), _row(0.6)], [0, 0], {0: 0}, {},
            id="back after an absence, the other looks less alike",
        ),
        pytest.param(
            [_row()], [0], {}, {0: [0]}, id="acquired, but an anchor that left looks the same",
        ),
        pytest.param(
            [_row(), _row(dt_s=0.2)], [0, 1], {1: 0}, {},
            id="acquired, the look-alike re-acquired by another percept: new for sure",
        ),
    ],
)  # fmt: skip
def test_a_decision_names_its_alternatives_where_continuity_is_broken(
    rows: list[list[float]], percepts: list[int], chosen: dict[int, int],
    expected: dict[int, list[int]],
) -> None:  # fmt: skip
    assert _alts(rows, percepts, chosen) == expected


def _heals(
    rows: list[list[float]],
    *,
    percepts: list[int],
    slots: list[int],
    own: dict[int, int],
    seen: dict[int, float],
    born: float = 100.0,
) -> dict[int, int]:
    """Percepts of ``own`` re-acquire young anchors born at ``born``; ``seen``: last
    sighting of each candidate slot."""
    p = np.array(percepts, dtype=np.intp)
    s = np.array(slots, dtype=np.int32)
    return heals(
        [(p, s, np.array(rows, dtype=np.float64))],
        own,
        dict.fromkeys(own, born),
        lambda xs: [seen.get(x, 0.0) for x in xs],
        MatchConfig(),
    )


def _color(look: float, color: float) -> list[float]:
    row = _row(look)
    row[1] = color
    return row


@pytest.mark.parametrize(
    ("rows", "percepts", "slots", "own", "seen", "expected"),
    [
        pytest.param(
            [_row(dt_s=0.2), _row()], [0, 0], [0, 1], {0: 0}, {1: 97.0}, {0: 1},
            id="left 3 s before the young anchor appeared, looks the same: one object",
        ),
        pytest.param(
            [_row(dt_s=0.2), _row()], [0, 0], [0, 1], {0: 0}, {1: 101.0}, {},
            id="seen after the young anchor appeared: two objects",
        ),
        pytest.param(
            [_row(dt_s=0.2), _row()], [0, 0], [0, 1], {0: 0}, {1: 100.0 - 400.0}, {},
            id="gone 400 s before: not just put back",
        ),
        pytest.param(
            [_row(dt_s=0.2), _row(d_m=3.0)], [0, 0], [0, 1], {0: 0}, {1: 97.0}, {},
            id="3 m away",
        ),
        pytest.param(
            [_row(dt_s=0.2), _color(0.9, 0.6)], [0, 0], [0, 1], {0: 0}, {1: 97.0}, {},
            id="colour 0.6: another object put in its place",
        ),
        pytest.param(
            [_row(dt_s=0.2), _row(), _row(0.85)], [0, 0, 0], [0, 1, 2], {0: 0},
            {1: 97.0, 2: 95.0}, {},
            id="two anchors that left look alike: ambiguous, no heal",
        ),
        pytest.param(
            [_row(dt_s=0.2), _row()], [0, 0], [0, 1], {0: 0, 1: 1}, {1: 97.0}, {},
            id="another percept re-acquires the older anchor",
        ),
        pytest.param(
            [_row(dt_s=0.2), _row(0.7), _row(dt_s=0.2), _row(0.95)], [0, 0, 1, 1],
            [0, 2, 1, 2], {0: 0, 1: 1}, {2: 97.0}, {1: 2},
            id="two young anchors want one older anchor: the better-looking heals",
        ),
    ],
)  # fmt: skip
def test_a_young_anchor_heals_into_the_older_one_it_is(
    rows: list[list[float]], *, percepts: list[int], slots: list[int], own: dict[int, int],
    seen: dict[int, float], expected: dict[int, int],
) -> None:  # fmt: skip
    assert _heals(rows, percepts=percepts, slots=slots, own=own, seen=seen) == expected

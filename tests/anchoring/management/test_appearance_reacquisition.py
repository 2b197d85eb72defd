"""Re-acquisition by appearance alone: which refused pairs a percept may still take."""

from __future__ import annotations

import math

import numpy as np
import pytest

from anchoring.management.matcher import MatchConfig, _alternatives, _by_appearance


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
    found = _by_appearance(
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
def test_which_anchor_a_percept_takes_by_appearance(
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
    return _alternatives(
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

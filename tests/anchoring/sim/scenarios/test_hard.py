"""The harder scenario families: what each one sets up, checked on its ground truth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from anchoring.sim.scenarios import AMBIGUOUS, BUILDERS, build, run_scenario
from anchoring.sim.scenarios.hard import FLICKER, HARD_BUILDERS, SMALL_CATEGORIES
from anchoring.sim.scenarios.library import OFF_VIEW
from anchoring.sim.scenes import render


def test_every_hard_family_is_registered_and_the_ambiguous_ones_are_named() -> None:
    assert set(HARD_BUILDERS) <= set(BUILDERS)
    assert set(AMBIGUOUS) <= set(BUILDERS)
    assert {"replaced_lookalike", "moved_lookalike"} == set(AMBIGUOUS)


@pytest.mark.parametrize("seed", [10_000, 10_001, 5_003])
def test_replaced_lookalike_puts_a_near_identical_object_in_the_same_spot(seed: int) -> None:
    sc = build("replaced_lookalike", seed)
    gone, newcomer = sc.sequence.tracks[:2]
    assert gone.obj.category == newcomer.obj.category
    assert max(abs(a - b) for a, b in zip(gone.obj.color, newcomer.obj.color, strict=True)) <= 18
    assert math.dist(gone.obj.position[:2], newcomer.obj.position[:2]) < 1e-9
    assert newcomer.appear > gone.disappear


@pytest.mark.parametrize("seed", [10_000, 10_007])
def test_moved_lookalike_moves_one_twin_while_the_other_stays_in_view(seed: int) -> None:
    sc = build("moved_lookalike", seed)
    moved, twin = sc.sequence.tracks[:2]
    assert (moved.obj.category, moved.obj.color) == (twin.obj.category, twin.obj.color)
    leave, back = moved.keys[1].t, moved.keys[-1].t
    start = sc.sequence.scene_pose(1, leave - 0.1)[0]
    end = sc.sequence.scene_pose(1, back + 0.1)[0]
    assert 0.2 - 1e-6 <= math.dist(start[:2], end[:2]) <= 1.2
    middle = render(sc.sequence.scene_at((leave + back) / 2)).truth
    visible = {t.object_id for t in middle if t.visible}
    assert 2 in visible
    assert 1 not in visible


@pytest.mark.parametrize(("seed", "moved"), [(10_000, False), (10_001, True)])
def test_long_absence_keeps_watching_for_minutes_and_puts_the_object_back(
    seed: int, moved: bool
) -> None:
    sc = build("long_absence", seed)
    track = sc.sequence.tracks[0]
    leave, back = track.keys[1].t, track.keys[-1].t
    assert 60.0 <= back - leave <= 240.0
    times = sc.sequence.times()
    assert np.all(np.diff(times) > 0)
    during = times[(times > leave) & (times < back)]
    assert len(during) >= 3  # the rest of the table is seen while the object is gone
    assert all(sc.sequence.scene_pose(1, float(t))[0] == OFF_VIEW for t in during)
    assert (times > back).sum() >= 10
    shift = math.dist(track.keys[0].position[:2], track.keys[-1].position[:2])
    assert (shift > 0.1) is moved
    assert shift <= 0.5 + 1e-6


def test_class_flicker_carries_its_own_cnn_noise_into_the_percepts() -> None:
    sc = build("class_flicker", 10_002)
    assert sc.confusion == FLICKER
    categories = sc.categories()
    frames = list(run_scenario(sc, seed=sc.seed))
    cups = [
        p.category
        for f in frames
        for p, label in zip(f.percepts, f.labels, strict=True)
        if label == 1
    ]
    assert len(cups) > 10
    right = sum(c == categories[1] for c in cups) / len(cups)
    assert 0.2 < right < 0.7  # top-1 right about 45% of the time, not 73%
    assert len(set(cups)) >= 3  # it flickers among the look-alike classes


def test_clutter_crowds_twenty_small_objects_that_perception_separates() -> None:
    sc = build("clutter", 10_003)
    objects = [t.obj for t in sc.sequence.tracks]
    assert len(objects) >= 20
    assert {o.category for o in objects} <= set(SMALL_CATEGORIES)
    xs = [o.position[0] for o in objects]
    ys = [o.position[1] for o in objects]
    assert (max(xs) - min(xs)) * (max(ys) - min(ys)) <= 0.5
    frames = list(run_scenario(sc, seed=sc.seed))
    first = frames[0]
    found = {label for label in first.labels if label}
    assert len(found) >= 0.8 * len(first.visible)


@pytest.mark.parametrize("seed", [5_001, 10_004])
def test_revisit_comes_back_after_half_an_hour_or_more_to_a_changed_table(seed: int) -> None:
    sc = build("revisit", seed)
    times = sc.sequence.times()
    gaps = np.diff(times)
    assert gaps.max() >= 1800.0  # one jump: the robot was away
    assert int((gaps > 1.0).sum()) == 1
    before, after = times[times < times[0] + 10], times[times > times[-1] - 10]
    seen_before = {o.object_id for o in sc.sequence.scene_at(float(before[-1])).objects}
    seen_after = {o.object_id for o in sc.sequence.scene_at(float(after[0])).objects}
    assert len(seen_before - seen_after) == 1  # one taken away
    assert 1 <= len(seen_after - seen_before) <= 2  # one or two new
    assert len(seen_before & seen_after) >= 3


@pytest.mark.parametrize("seed", [5_002, 10_005])
def test_moved_far_moves_an_object_one_to_two_metres_out_of_view(seed: int) -> None:
    sc = build("moved_far", seed)
    track = sc.sequence.tracks[0]
    start, end = track.keys[0].position, track.keys[-1].position
    assert 1.0 <= math.dist(start[:2], end[:2]) <= 2.0
    assert track.obj.category not in {t.obj.category for t in sc.sequence.tracks[1:]}
    t_move = track.keys[1].t
    seen = {t.object_id for t in render(sc.sequence.scene_at(t_move)).truth if t.visible}
    assert 1 not in seen  # moved while out of view
    later = [t for t in sc.sequence.times() if t > t_move + 2.0]
    at_end = render(sc.sequence.scene_at(float(later[-1]))).truth
    assert any(t.object_id == 1 and t.visible for t in at_end)  # and seen at its new place

"""Ground-truth scenarios: CNN-like class noise, the hard cases, rendering + perception, cache."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from anchoring.sim.scenarios import BUILDERS, ConfusionModel, ScenarioFrame, build, run_scenario
from anchoring.sim.scenarios.cache import cached_frames, load_frames, save_frames
from anchoring.sim.scenarios.library import OFF_VIEW
from anchoring.sim.scenes import render


@pytest.mark.parametrize(("top1", "top5"), [(0.73, 0.92), (0.5, 0.8), (1.0, 1.0), (0.0, 0.3)])
def test_confusion_model_has_the_configured_rates(top1: float, top5: float) -> None:
    model = ConfusionModel(top1=top1, top5=top5)
    got1, got5 = model.rates("coffee_mug", np.random.default_rng(1), n=4000)
    assert got1 == pytest.approx(top1, abs=0.025)
    assert got5 == pytest.approx(top5, abs=0.025)


def test_confusion_model_output_is_ranked_and_mostly_look_alikes() -> None:
    model = ConfusionModel(persistence=0.0)
    rng = np.random.default_rng(2)
    look_alikes = 0
    for _ in range(500):
        out = model.classify("coffee_mug", rng)
        probs = [c.probability for c in out]
        assert len(out) == 5
        assert probs == sorted(probs, reverse=True)
        assert sum(probs) <= 1.0 + 1e-9
        assert all(c.synset.endswith((".n.01", ".n.02", ".n.03")) for c in out)
        look_alikes += out[0].category in ("cup", "espresso_cup", "pitcher", "measuring_cup")
    assert look_alikes > 0.5 * 500 * (1 - 0.73)


def test_confusion_errors_persist_over_frames() -> None:
    model = ConfusionModel(persistence=1.0)
    rng = np.random.default_rng(3)
    first = model.classify("apple", rng)
    again = model.classify("apple", rng, first)
    assert [c.category for c in again] == [c.category for c in first]


def test_confusion_model_rejects_impossible_rates() -> None:
    with pytest.raises(ValueError, match="top1"):
        ConfusionModel(top1=0.9, top5=0.8)


@pytest.mark.parametrize("name", list(BUILDERS))
def test_builders_are_deterministic_and_identified(name: str) -> None:
    a, b = build(name, 5), build(name, 5)
    assert a.events == b.events
    assert [t.obj for t in a.sequence.tracks] == [t.obj for t in b.sequence.tracks]
    ids = [t.obj.object_id for t in a.sequence.tracks]
    assert len(ids) == len(set(ids)) >= 3
    assert build(name, 6).events != a.events or build(name, 6).sequence != a.sequence


def test_twins_are_identical_but_apart_and_the_second_comes_while_the_first_is_seen() -> None:
    sc = build("twins", 1)
    first, second = sc.sequence.tracks[:2]
    assert first.obj.category == second.obj.category
    assert first.obj.color == second.obj.color
    assert first.obj.size == second.obj.size
    assert math.dist(first.obj.position[:2], second.obj.position[:2]) >= 0.15
    assert first.present(second.appear)
    assert not second.present(second.appear - 0.1)


@pytest.mark.parametrize(("name", "moved"), [("leave_return", False), ("moved_unseen", True)])
def test_objects_leave_the_view_and_come_back(name: str, moved: bool) -> None:
    sc = build(name, 2)
    track = sc.sequence.tracks[0]
    leave, back = track.keys[1].t, track.keys[-1].t
    oid = track.obj.object_id
    before = sc.sequence.scene_pose(oid, leave - 0.1)[0]
    gone = sc.sequence.scene_pose(oid, (leave + back) / 2)[0]
    after = sc.sequence.scene_pose(oid, back + 0.1)[0]
    assert gone == OFF_VIEW
    truth = {t.object_id: t for t in render(sc.sequence.scene_at((leave + back) / 2)).truth}
    assert not truth[oid].visible
    assert (math.dist(before, after) > 0.2) is moved


@pytest.mark.parametrize(("seed", "same_class"), [(4, False), (5, True)])
def test_replaced_puts_another_object_where_one_was_taken_away(seed: int, same_class: bool) -> None:
    sc = build("replaced", seed)
    gone, newcomer = sc.sequence.tracks[:2]
    assert (gone.obj.category == newcomer.obj.category) is same_class
    assert gone.obj.color != newcomer.obj.color or not same_class
    assert newcomer.appear > gone.disappear  # never both in view
    assert math.dist(gone.obj.position[:2], newcomer.obj.position[:2]) < 1e-9
    during = render(sc.sequence.scene_at((gone.disappear + newcomer.appear) / 2)).truth
    assert {t.object_id for t in during if t.visible}.isdisjoint({1, 2})


def test_swapped_objects_come_back_in_each_others_places() -> None:
    sc = build("swapped", 3)
    a, b = sc.sequence.tracks[:2]
    assert a.obj.category != b.obj.category
    end = sc.sequence.times()[-1]
    assert sc.sequence.scene_pose(1, end)[0][:2] == pytest.approx(b.obj.position[:2])
    assert sc.sequence.scene_pose(2, end)[0][:2] == pytest.approx(a.obj.position[:2])
    middle = (a.keys[1].t + a.keys[-1].t) / 2
    visible = {t.object_id for t in render(sc.sequence.scene_at(middle)).truth if t.visible}
    assert visible.isdisjoint({1, 2})


def test_lighting_changes_shift_the_colours() -> None:
    sc = build("lighting", 3)
    (t1, _), _ = sc.sequence.lighting_changes
    early = render(sc.sequence.scene_at(t1 - 0.5), seed=1).frame.rgb.astype(float)
    late = render(sc.sequence.scene_at(t1 + 0.1), seed=1).frame.rgb.astype(float)
    assert np.abs(early.mean(axis=(0, 1)) - late.mean(axis=(0, 1))).max() > 3.0


@pytest.fixture(scope="module")
def perceived() -> list[ScenarioFrame]:
    return list(run_scenario(build("twins", 4), seed=4, stride=8))


def test_runner_labels_percepts_with_their_objects_in_the_world_frame(
    perceived: list[ScenarioFrame],
) -> None:
    sc = build("twins", 4)
    assert [f.index for f in perceived] == list(range(0, len(sc.sequence.times()), 8))
    for frame in perceived:
        truth = {t.object_id: t for t in frame.truth}
        assert set(frame.labels) <= set(truth) | {0}
        assert {oid for oid in frame.labels if oid} == frame.visible
        for p, oid in zip(frame.percepts, frame.labels, strict=True):
            # the centroid of the visible surface lies within the object's box
            assert math.dist(p.position, truth[oid].position) < 0.08
            assert len(p.top_k) == 5
            assert p.category == p.top_k[0].category
            assert p.color is not None
            assert p.size is not None


def test_frame_cache_round_trips(perceived: list[ScenarioFrame], tmp_path: Path) -> None:
    path = tmp_path / "frames.npz"
    save_frames(path, perceived)
    loaded = load_frames(path)
    assert [f.index for f in loaded] == [f.index for f in perceived]
    for a, b in zip(loaded, perceived, strict=True):
        assert a.labels == b.labels
        assert a.t == b.t
        assert a.visible == b.visible
        for p, q in zip(a.percepts, b.percepts, strict=True):
            assert p.position == q.position
            assert p.extent == q.extent
            np.testing.assert_array_equal(p.color_histogram, q.color_histogram)
            np.testing.assert_array_equal(p.fsum, q.fsum)
            assert p.top_k == q.top_k
            assert p.color == q.color
            assert p.size == q.size


def test_writers_of_one_run_at_once_leave_it_whole(
    perceived: list[ScenarioFrame], tmp_path: Path
) -> None:
    from concurrent.futures import ThreadPoolExecutor

    path = tmp_path / "frames.npz"
    with ThreadPoolExecutor(4) as pool:  # a --jobs pool and another command on one cache
        list(pool.map(lambda _: save_frames(path, perceived), range(8)))
    assert [f.labels for f in load_frames(path)] == [f.labels for f in perceived]
    assert [p.name for p in tmp_path.iterdir()] == ["frames.npz"]  # no temporary left


def test_cached_frames_renders_once(tmp_path: Path) -> None:
    sc = build("leave_return", 9)
    counted: list[int] = []
    first = cached_frames(sc, seed=9, cache_dir=tmp_path, progress=counted.append)
    assert len(list(tmp_path.glob("*.npz"))) == 1
    second = cached_frames(sc, seed=9, cache_dir=tmp_path)
    assert [f.labels for f in first] == [f.labels for f in second]
    assert sum(counted) == len(first) == len(sc.sequence.times())

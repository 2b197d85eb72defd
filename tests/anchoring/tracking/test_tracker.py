"""The relational tracker on hand-made frames: containment, carrying, occlusion, loss, storing."""

from __future__ import annotations

import math

import pytest

from anchoring.model import AnchorState, Vec3
from anchoring.store.codec import decode_tracking, encode_tracking
from anchoring.tracking import AnchorTracker, TrackerConfig, stored_belief
from tests.anchoring.ferretdb_shapes import dotted_keys, nested_arrays
from tests.anchoring.tracking.helpers import (
    BALL,
    CUP,
    HAND,
    MUG,
    Scene,
    hypotheses,
    make_anchor,
    on_table,
)

PACKET = (0.19, 0.07, 0.27)


def _ball_under_cup(scene: Scene) -> None:
    """A ball seen on the table; a cup waiting behind it is put over it (frame 1)."""
    scene.anchors["ball-1"] = make_anchor("ball-1", on_table(0, 0, BALL), BALL, color="yellow")
    scene.anchors["cup-1"] = make_anchor("cup-1", on_table(0, 0.13, CUP), CUP)
    scene.anchors["mug-1"] = make_anchor("mug-1", on_table(0.35, 0.05, MUG), MUG, color="red")
    scene.frame({"cup-1": on_table(0, 0, CUP), "mug-1": on_table(0.35, 0.05, MUG)})


def test_a_ball_under_a_cup_moves_with_the_cup(scene: Scene) -> None:
    _ball_under_cup(scene)
    assert scene.state("ball-1") is AnchorState.TRACKED
    first = hypotheses(scene, "ball-1")
    assert next((h.relation, h.of) for h in first) == ("under", "cup-1")
    assert len(first) == 2  # or it stayed where it was, hidden by the cup
    assert sum(h.p for h in first) == pytest.approx(1.0, abs=1e-3)
    scene.run(
        20,
        lambda k: {"cup-1": on_table(0.02 * (k + 1), 0, CUP), "mug-1": on_table(0.35, 0.05, MUG)},
    )
    best = hypotheses(scene, "ball-1")[0]
    assert (best.relation, best.of, best.carried) == ("under", "cup-1", True)
    assert best.p > 0.9
    ball = scene.anchors["ball-1"]
    assert ball.state is AnchorState.TRACKED
    assert ball.position[0] == pytest.approx(0.40, abs=0.01)
    assert ball.position[2] == pytest.approx(on_table(0, 0, BALL)[2], abs=1e-6)
    assert ball.last_seen == pytest.approx(scene.t - 21 * 0.1)


def test_a_still_hidden_ball_costs_no_writes(scene: Scene) -> None:
    _ball_under_cup(scene)
    scene.run(15, lambda k: {"cup-1": on_table(0, 0, CUP), "mug-1": on_table(0.35, 0.05, MUG)})
    assert scene.state("ball-1") is AnchorState.TRACKED
    later = [e for frame in scene.log[3:] for e in frame if e.symbol == "ball-1"]
    assert later == []


@pytest.mark.parametrize(
    ("seen", "lost"),
    [
        ("neighbours", True),  # the place is in view: it is not there
        ("nothing", False),  # the camera turned away: no evidence
        ("far objects", False),  # the camera looks elsewhere
    ],
)
def test_an_unseen_object_is_lost_only_where_it_should_have_been_seen(
    scene: Scene, seen: str, lost: bool
) -> None:
    scene.anchors["mug-1"] = make_anchor("mug-1", on_table(0, 0, MUG), MUG)
    scene.anchors["apple-1"] = make_anchor("apple-1", on_table(0.25, 0, BALL), BALL, color="red")
    scene.anchors["box-1"] = make_anchor("box-1", on_table(-0.2, 0.1, CUP), CUP, color="green")
    scene.anchors["book-1"] = make_anchor("book-1", on_table(1.5, 0, MUG), MUG, color="white")
    frames: dict[str, dict[str, Vec3]] = {
        "neighbours": {
            "apple-1": on_table(0.25, 0, BALL),
            "box-1": on_table(-0.2, 0.1, CUP),
        },
        "nothing": {},
        "far objects": {"book-1": on_table(1.5, 0, MUG)},
    }
    scene.run(50, lambda k: frames[seen])
    mug = scene.anchors["mug-1"]
    assert (mug.state is AnchorState.LOST) is lost
    if lost:
        assert scene.tracking("mug-1").reason == "gone"
        assert mug.position == on_table(0, 0, MUG)  # where it was last seen
        lost_at = next(
            k for k, frame in enumerate(scene.log) for e in frame if e.state is AnchorState.LOST
        )
        assert lost_at < 40  # within 4 s, not tracked forever
    else:
        assert hypotheses(scene, "mug-1")[0].relation == "at"


def test_what_a_hand_carries_out_of_view_ends_lost(scene: Scene) -> None:
    scene.anchors["apple-1"] = make_anchor("apple-1", on_table(0, 0, BALL), BALL, color="red")
    scene.anchors["hand-1"] = make_anchor(
        "hand-1", on_table(0, 0, HAND), HAND, color="pink", velocity=(0.0, 0.3)
    )
    scene.anchors["mug-1"] = make_anchor("mug-1", on_table(0.3, 0.1, MUG), MUG)
    scene.frame({"hand-1": on_table(0, 0, HAND), "mug-1": on_table(0.3, 0.1, MUG)})
    # the hand carries it towards the camera, then leaves the view
    for k in range(1, 6):
        scene.frame({"hand-1": on_table(0, -0.05 * k, HAND), "mug-1": on_table(0.3, 0.1, MUG)})
    assert hypotheses(scene, "apple-1")[0].of == "hand-1"
    assert scene.anchors["apple-1"].position[1] == pytest.approx(-0.25, abs=0.02)
    scene.run(20, lambda k: {"mug-1": on_table(0.3, 0.1, MUG)})
    assert scene.state("hand-1") is AnchorState.LOST
    assert scene.state("apple-1") is AnchorState.LOST
    assert scene.anchors["apple-1"].position == on_table(0, 0, BALL)


@pytest.mark.parametrize(("arrives", "tracked"), [(False, False), (True, True)])
def test_only_an_object_that_came_in_front_hides_it(
    scene: Scene, arrives: bool, tracked: bool
) -> None:
    scene.anchors["mug-1"] = make_anchor("mug-1", on_table(0, 0, MUG), MUG)
    scene.anchors["apple-1"] = make_anchor("apple-1", on_table(0.3, 0, BALL), BALL, color="red")
    start = 0.4 if arrives else 0.0
    scene.anchors["packet-1"] = make_anchor(
        "packet-1", on_table(start, -0.15, PACKET), PACKET, color="yellow"
    )
    for k in range(1, 41):
        x = max(start - 0.05 * k, 0.0)
        seen = {"packet-1": on_table(x, -0.15, PACKET), "apple-1": on_table(0.3, 0, BALL)}
        if x > 0.05:
            seen["mug-1"] = on_table(0, 0, MUG)
        scene.frame(seen)
    assert (scene.state("mug-1") is AnchorState.TRACKED) is tracked
    if tracked:
        best = hypotheses(scene, "mug-1")[0]
        assert (best.relation, best.of) == ("behind", "packet-1")


def test_two_look_alike_cups_passing_close_share_the_belief(scene: Scene) -> None:
    _ball_under_cup(scene)
    scene.anchors["cup-2"] = make_anchor("cup-2", on_table(0.3, 0.06, CUP), CUP)
    for k in range(1, 16):
        jitter = 0.008 if k % 2 else -0.008
        scene.frame(
            {
                "cup-1": on_table(0.02 * k, jitter, CUP),
                "cup-2": on_table(0.3 - 0.02 * k, 0.06 - jitter, CUP),
                "mug-1": on_table(0.35, 0.3, MUG),
            }
        )
    weights = {h.of: h.p for h in hypotheses(scene, "ball-1")}
    assert max(weights, key=weights.__getitem__) == "cup-1"
    assert weights.get("cup-2", 0.0) > 0.005


def test_a_cup_that_reappears_under_a_new_symbol_keeps_the_ball(scene: Scene) -> None:
    _ball_under_cup(scene)
    for k in range(1, 6):
        scene.frame({"cup-1": on_table(0.03 * k, 0, CUP), "mug-1": on_table(0.35, 0.3, MUG)})
    # anchoring misses the moving cup and makes a new anchor for it
    scene.frame(
        {"mug-1": on_table(0.35, 0.3, MUG)}, new={"cup-9": ("blue", CUP, on_table(0.18, 0, CUP))}
    )
    for k in range(7, 12):
        scene.frame({"cup-9": on_table(0.03 * k, 0, CUP), "mug-1": on_table(0.35, 0.3, MUG)})
    best = hypotheses(scene, "ball-1")[0]
    assert best.of == "cup-9"
    assert scene.anchors["ball-1"].position[0] == pytest.approx(0.33, abs=0.02)


def test_a_new_look_alike_where_it_was_believed_to_be_replaces_it(scene: Scene) -> None:
    scene.anchors["mug-1"] = make_anchor("mug-1", on_table(0, 0, MUG), MUG)
    scene.run(10, lambda k: {})
    assert scene.state("mug-1") is AnchorState.TRACKED
    scene.frame({}, new={"mug-2": ("blue", MUG, on_table(0.01, 0, MUG))})
    assert scene.state("mug-1") is AnchorState.LOST
    assert scene.tracking("mug-1").reason == "replaced"
    assert scene.tracking("mug-1").successor == "mug-2"


def test_a_restarted_tracker_reads_its_beliefs_back(scene: Scene) -> None:
    _ball_under_cup(scene)
    scene.run(
        5, lambda k: {"cup-1": on_table(0.02 * (k + 1), 0, CUP), "mug-1": on_table(0.35, 0.05, MUG)}
    )
    before = {(h.relation, h.of) for h in hypotheses(scene, "ball-1")}
    restarted = Scene(AnchorTracker(), dict(scene.anchors), scene.t)
    restarted.run(
        5,
        lambda k: {
            "cup-1": on_table(0.12 + 0.02 * (k + 1), 0, CUP),
            "mug-1": on_table(0.35, 0.05, MUG),
        },
    )
    after = hypotheses(restarted, "ball-1")
    assert (after[0].relation, after[0].of) in before
    assert restarted.anchors["ball-1"].position[0] == pytest.approx(0.22, abs=0.02)
    assert restarted.tracking("ball-1").since == scene.tracking("ball-1").since


def test_the_stored_belief_is_valid_for_ferretdb_and_reads_back(scene: Scene) -> None:
    _ball_under_cup(scene)
    belief = scene.tracker.beliefs()["ball-1"]
    stored = stored_belief(belief)
    assert stored == scene.tracking("ball-1")  # what the estimate carried
    assert [(h.relation, h.of) for h in stored.hypotheses] == [
        (h.relation, h.ref) for h in sorted(belief.hypotheses, key=lambda h: -h.weight)
    ]
    assert math.isclose(sum(h.p for h in stored.hypotheses), 1.0, abs_tol=1e-3)
    doc = encode_tracking(stored)
    assert not nested_arrays(doc)
    assert not dotted_keys(doc)
    assert decode_tracking(doc) == stored


@pytest.mark.parametrize(
    "changes",
    [{"free_prior": 0.0}, {"capture_share": 1.0}, {"gone_tau_s": 0.0}, {"max_hypotheses": 0}],
)
def test_impossible_settings_are_refused(changes: dict[str, float]) -> None:
    with pytest.raises(ValueError, match="must be"):
        TrackerConfig(**changes)


def test_an_anchor_not_seen_for_long_is_left_as_it_is(scene: Scene) -> None:
    scene.anchors["mug-1"] = make_anchor("mug-1", on_table(0, 0, MUG), MUG, t=scene.t - 60.0)
    scene.anchors["apple-1"] = make_anchor("apple-1", on_table(0.25, 0, BALL), BALL, color="red")
    scene.run(5, lambda k: {"apple-1": on_table(0.25, 0, BALL)})
    assert scene.state("mug-1") is AnchorState.OBSERVED
    assert not any(e.symbol == "mug-1" for frame in scene.log for e in frame)


@pytest.mark.parametrize(
    ("point", "seen"),
    [
        ((0.0, 0.0, 0.8), True),  # the middle of the table
        ((2.0, 0.0, 0.8), False),  # far to the side
        ((0.0, -2.0, 0.8), False),  # behind the camera
        ((0.0, 8.0, 0.8), False),  # beyond the sensor's range
    ],
)
def test_a_camera_view_says_what_projects_into_the_image(
    point: tuple[float, float, float], seen: bool
) -> None:
    import numpy as np

    from anchoring.sim.scenes import Camera
    from anchoring.tracking import CameraView

    camera = Camera()
    view = CameraView(camera.position, camera.rotation(), camera.intrinsics)
    assert bool(view.in_view(np.array([point]))[0]) is seen


def test_with_a_camera_view_what_left_the_frustum_is_not_looked_for(scene: Scene) -> None:
    import numpy as np

    from anchoring.sim.scenes import Camera
    from anchoring.tracking import CameraView

    camera = Camera(position=(1.1, -0.95, 1.45), look_at=(1.1, 0.05, 0.75))  # turned right
    view = CameraView(camera.position, camera.rotation(), camera.intrinsics)
    mug, apple = on_table(0.0, 0.1, MUG), on_table(0.45, 0.1, BALL)
    assert view.in_view(np.array([apple, mug])).tolist() == [True, False]
    scene.anchors["mug-1"] = make_anchor("mug-1", mug, MUG)
    scene.anchors["apple-1"] = make_anchor("apple-1", apple, BALL, color="red")
    without = Scene(AnchorTracker(), dict(scene.anchors), scene.t)
    scene.tracker.view_at = lambda t: view
    for s in (scene, without):
        s.run(30, lambda k: {"apple-1": apple})
    # its neighbour is still seen, but the camera no longer covers it
    assert scene.state("mug-1") is AnchorState.TRACKED
    assert without.state("mug-1") is AnchorState.LOST  # estimated from the neighbour


def test_the_summary_for_the_anchors_topic_is_compact(scene: Scene) -> None:
    from anchoring.tracking.belief import tracking_summary

    _ball_under_cup(scene)
    assert tracking_summary(scene.anchors["cup-1"]) is None  # observed
    summary = tracking_summary(scene.anchors["ball-1"])
    assert summary is not None
    assert summary["hypotheses"][0] == {"relation": "under", "of": "cup-1", "p": 0.75}
    assert set(summary) == {"confidence", "since", "reason", "hypotheses"}

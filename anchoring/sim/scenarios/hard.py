"""Scenario families built to break anchoring (the held-out protocol's harder cases).

===================  ==========================================================================
name                 what happens
===================  ==========================================================================
replaced_lookalike   an object is taken away and a look-alike (same class, a slightly different
                     colour) is put down where it stood. Ground truth: a new object, but
                     nothing a sensor measures says so (ambiguous).
moved_lookalike      an object is moved 0.2-0.6 m while out of view, and an identical one stays
                     in view. Which anchor the returning object takes is ambiguous.
long_absence         an object is taken away for 1-4 minutes while the robot keeps watching the
                     table (a frame every 15 s), then put back at its place or up to 0.5 m away.
class_flicker        the CNN's top class flickers between related classes (cup / coffee_mug /
                     espresso_cup, one bottle for another) every frame; one object leaves and
                     comes back, another slides.
clutter              20-24 small objects crowded within 0.5 m²; one leaves and comes back, one
                     slides into a gap.
moved_far            on a 3.6 m table the camera looks at an object that looks like nothing
                     else, turns to the far end, and comes back to where the object was put
                     meanwhile: 1-2 m from where it stood.
revisit              the robot sees a table for 3 s and comes back 30-120 minutes later: most
                     objects stand where they stood (some nudged a few cm), one is gone, and
                     1-2 new ones stand there, one of them often a twin of an object present.
===================  ==========================================================================

``long_absence`` and ``clutter`` belong to the test split only
(:data:`anchoring.sim.scenarios.splits.TEST_ONLY`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Final

import numpy as np
from numpy.typing import NDArray

from anchoring.sim.scenarios.confusion import ConfusionModel
from anchoring.sim.scenarios.library import (
    DURATION_S,
    FPS,
    TABLE_CATEGORIES,
    Scenario,
    _away_and_back,
    _background,
    _obj,
    _on_table,
    _Placer,
    _sequence,
    _subject_among_others,
    default_camera,
)
from anchoring.sim.scenes import (
    CATALOG,
    Keyframe,
    SceneObject,
    Sequence,
    Table,
    Track,
    make_object,
)

# Footprints under ~10 cm: 20+ of them fit in 0.5 m² with gaps a segmenter can see.
SMALL_CATEGORIES: Final = (
    "coffee_mug", "cup", "apple", "orange", "tennis_ball", "beer_bottle", "water_bottle",
    "pop_bottle", "soap_dispenser",
)  # fmt: skip
ABSENCE_STEP_S: Final = 15.0
# Top-1 right less than half the time, and a wrong top class almost always a look-alike.
FLICKER: Final = ConfusionModel(top1=0.45, top5=0.97, group_bias=0.95, persistence=0.15)


@dataclass(frozen=True, slots=True)
class GappedSequence(Sequence):
    """A sequence rendered at the given frame times (seconds from its start), not at fps."""

    frame_times: tuple[float, ...] = field(default=())

    def times(self) -> NDArray[np.float64]:
        if not self.frame_times:
            return Sequence.times(self)
        return np.asarray(self.frame_times, dtype=np.float64)


def _look_alike(rgb: tuple[int, int, int], rng: np.random.Generator) -> tuple[int, int, int]:
    """A colour a person would call the same: each channel within ±18 of ``rgb``."""
    jitter = rng.integers(-18, 19, size=3)
    r, g, b = (int(np.clip(c + d, 0, 255)) for c, d in zip(rgb, jitter, strict=True))
    return (r, g, b)


def replaced_lookalike(seed: int) -> Scenario:
    """An object is taken away; a look-alike is put down at the same spot (a new object)."""
    rng = np.random.default_rng([seed, 10])
    table = Table()
    placer = _Placer(rng, table)
    cat = TABLE_CATEGORIES[int(rng.integers(len(TABLE_CATEGORIES)))]
    xy = placer.place(cat)
    gone = _obj(1, cat, table, xy, rng)
    color = _look_alike(CATALOG[cat].color, rng)
    newcomer = make_object(2, cat, table, xy[0], xy[1], yaw=float(rng.uniform(0, math.pi)),
                           color=color)  # fmt: skip
    others = _background(
        rng, placer, table=table, first_id=3, n=int(rng.integers(2, 5)), exclude=(cat,)
    )
    leave = float(rng.uniform(1.0, 2.5))
    back = leave + float(rng.uniform(1.0, 3.0))
    tracks = [Track(gone, disappear=leave), Track(newcomer, appear=back), *others]
    return Scenario(
        "replaced_lookalike",
        seed,
        _sequence(tracks, table),
        (f"{cat} #1 taken away at {leave:.1f}s; a look-alike {cat} (#2, colour {color}) "
         f"put there at {back:.1f}s",),
    )  # fmt: skip


def moved_lookalike(seed: int) -> Scenario:
    """An object is moved while out of view; its identical twin stays in view."""
    rng = np.random.default_rng([seed, 11])
    table = Table()
    placer = _Placer(rng, table)
    cat = str(rng.choice(["coffee_mug", "cup", "apple", "beer_bottle", "orange"]))
    xy1 = placer.place(cat)
    xy2 = placer.place(cat, away_from=xy1, min_distance=0.15)
    first = _obj(1, cat, table, xy1, rng)
    twin = replace(first, object_id=2, position=_on_table(table, first, xy2))
    others = _background(
        rng, placer, table=table, first_id=3, n=int(rng.integers(2, 4)), exclude=(cat,)
    )
    placer.release(xy1)
    new_xy = placer.place(cat, away_from=xy1, min_distance=0.2)
    leave = float(rng.uniform(1.0, 2.5))
    back = leave + float(rng.uniform(2.0, 4.0))
    tracks = [
        _away_and_back(first, leave, back, _on_table(table, first, new_xy)),
        Track(twin),
        *others,
    ]
    return Scenario(
        "moved_lookalike",
        seed,
        _sequence(tracks, table),
        (f"{cat} #1 out of view {leave:.1f}-{back:.1f}s, back "
         f"{math.dist(xy1, new_xy) * 100:.0f} cm away; its twin #2 stays in view",),
    )  # fmt: skip


def long_absence(seed: int) -> Scenario:
    """An object is gone for minutes while the robot keeps watching the rest of the table."""
    rng = np.random.default_rng([seed, 12])
    table = Table()
    placer = _Placer(rng, table)
    cat, xy, obj, others = _subject_among_others(rng, table, placer)
    moved = seed % 2 == 1
    new_xy = xy
    if moved:
        placer.release(xy)
        new_xy = placer.place(cat, away_from=xy, min_distance=0.15)
        if math.dist(xy, new_xy) > 0.5:  # put back near where it was, as people do
            f = 0.5 / math.dist(xy, new_xy)
            new_xy = (xy[0] + f * (new_xy[0] - xy[0]), xy[1] + f * (new_xy[1] - xy[1]))
    leave = float(rng.uniform(1.0, 2.0))
    back = leave + float(rng.uniform(60.0, 240.0))
    tail = 3.0
    dense = np.arange(0.0, leave + 1.0, 1.0 / FPS)
    sparse = np.arange(leave + ABSENCE_STEP_S, back, ABSENCE_STEP_S)
    after = back + np.arange(0.0, tail, 1.0 / FPS) + 1.0 / FPS
    times = tuple(float(t) for t in np.concatenate([dense, sparse, after]))
    track = _away_and_back(obj, leave, back, _on_table(table, obj, new_xy))
    sequence = GappedSequence(
        (track, *others),
        duration=times[-1],
        fps=FPS,
        table=table,
        camera=default_camera(),
        frame_times=times,
    )
    where = f"{math.dist(xy, new_xy) * 100:.0f} cm away" if moved else "at the same place"
    return Scenario(
        "long_absence",
        seed,
        sequence,
        (f"{cat} #1 away {leave:.1f}-{back:.0f}s ({(back - leave) / 60:.1f} min), back {where}",),
    )


def _return_and_slide(
    objs: list[SceneObject],
    rng: np.random.Generator,
    *,
    slide: tuple[float, float],
    slide_s: float,
) -> tuple[list[Track], tuple[float, float, float], float]:
    """#1 leaves the view and comes back to its place, #2 slides up to ``slide`` (x, y)
    metres over ``slide_s`` seconds, the rest stand. Returns the tracks, (leave, back,
    slide start) and the distance slid."""
    leave = float(rng.uniform(1.0, 2.5))
    back = leave + float(rng.uniform(1.5, 3.0))
    mover = objs[1]
    dx = float(rng.uniform(-slide[0], slide[0]))
    dy = float(rng.uniform(-slide[1], slide[1]))
    to = (mover.position[0] + dx, mover.position[1] + dy, mover.position[2])
    t_slide = float(rng.uniform(2.0, 5.0))
    tracks = [
        _away_and_back(objs[0], leave, back, objs[0].position),
        Track(mover, (Keyframe(0.0, mover.position, mover.yaw),
                      Keyframe(t_slide, mover.position, mover.yaw),
                      Keyframe(t_slide + slide_s, to, mover.yaw))),
        *(Track(o) for o in objs[2:]),
    ]  # fmt: skip
    return tracks, (leave, back, t_slide), math.dist(mover.position[:2], to[:2])


def class_flicker(seed: int) -> Scenario:
    """The CNN's class flickers among look-alike classes while objects leave and slide."""
    rng = np.random.default_rng([seed, 13])
    table = Table()
    placer = _Placer(rng, table)
    cats = ["coffee_mug", "cup", *(str(c) for c in rng.choice(
        ["beer_bottle", "water_bottle", "pop_bottle", "apple", "orange", "tennis_ball"],
        size=int(rng.integers(2, 4)), replace=False))]  # fmt: skip
    objs = [_obj(i + 1, c, table, placer.place(c), rng) for i, c in enumerate(cats)]
    tracks, (leave, back, t_slide), _ = _return_and_slide(objs, rng, slide=(0.1, 0.06),
                                                         slide_s=1.5)  # fmt: skip
    return Scenario(
        "class_flicker",
        seed,
        _sequence(tracks, table),
        (f"CNN top-1 {FLICKER.top1:.0%}, wrong classes from the look-alike group",
         f"coffee_mug #1 away {leave:.1f}-{back:.1f}s, back at its place",
         f"cup #2 slides at t={t_slide:.1f}s"),
        confusion=FLICKER,
    )  # fmt: skip


def clutter(seed: int) -> Scenario:
    """20-24 small objects within 0.5 m²; one leaves and comes back, one slides."""
    rng = np.random.default_rng([seed, 14])
    table = Table()
    # 0.84 m x 0.55 m = 0.46 m² of table, 1-2 cm between neighbours
    placer = _Placer(rng, table, x_range=0.42, y_range=(-0.25, 0.3), gap=0.015)
    n = int(rng.integers(20, 25))
    objs = []
    for i in range(n):
        cat = SMALL_CATEGORIES[int(rng.integers(len(SMALL_CATEGORIES)))]
        objs.append(_obj(i + 1, cat, table, placer.place(cat), rng))
    tracks, (leave, back, t_slide), slid = _return_and_slide(objs, rng, slide=(0.04, 0.03),
                                                            slide_s=1.0)  # fmt: skip
    return Scenario(
        "clutter",
        seed,
        _sequence(tracks, table),
        (f"{n} objects within 0.46 m²", f"#1 away {leave:.1f}-{back:.1f}s, back at its place",
         f"#2 slides {slid * 100:.0f} cm at t={t_slide:.1f}s"),
    )  # fmt: skip


def moved_far(seed: int) -> Scenario:
    """An object with a unique look is moved 1-2 m while the camera looks elsewhere."""
    rng = np.random.default_rng([seed, 16])
    table = Table(size=(3.6, 1.0))
    placer = _Placer(rng, table, x_range=1.6)
    cat = TABLE_CATEGORIES[int(rng.integers(len(TABLE_CATEGORIES)))]
    side = float(rng.choice([-1.0, 1.0]))
    xy = (side * float(rng.uniform(1.0, 1.5)), float(rng.uniform(-0.2, 0.25)))
    # 1-2 m towards the middle, but short of what the camera sees from the far end (module
    # docs: the camera looks away, the object is moved, the camera comes to its new place)
    far = -side * 1.6
    lo, hi = sorted((xy[0] - side * 1.0, xy[0] - side * min(2.0, abs(xy[0]) + 0.5)))
    new_xy = (float(rng.uniform(lo, hi)), float(rng.uniform(-0.2, 0.25)))
    radius = 0.5 * math.hypot(*CATALOG[cat].size[:2])
    placer.placed += [(*xy, radius), (*new_xy, radius)]  # keep both places free
    others = _background(
        rng, placer, table=table, first_id=2, n=int(rng.integers(6, 10)), exclude=(cat,)
    )
    obj = _obj(1, cat, table, xy, rng)
    t_move = 4.0
    pan_keys = ((0.0, xy[0]), (1.0, xy[0]), (3.5, far), (4.5, far), (6.5, new_xy[0]),
                (DURATION_S, new_xy[0]))  # fmt: skip
    keys = (
        Keyframe(0.0, obj.position, obj.yaw),
        Keyframe(t_move, obj.position, obj.yaw),
        Keyframe(t_move + 0.01, _on_table(table, obj, new_xy), obj.yaw),
    )
    return Scenario(
        "moved_far",
        seed,
        _sequence([Track(obj, keys), *others], table, pan=pan_keys),
        (f"{cat} #1 moved {math.dist(xy, new_xy) * 100:.0f} cm at t={t_move:.1f}s while the "
         f"camera looks at x={far:+.1f} m",),
    )  # fmt: skip


def revisit(seed: int) -> Scenario:
    """The robot comes back to a table after half an hour or more (anchors hours old)."""
    rng = np.random.default_rng([seed, 15])
    table = Table()
    placer = _Placer(rng, table)
    n = int(rng.integers(4, 7))
    tracks = _background(rng, placer, table=table, first_id=1, n=n)
    away = float(rng.uniform(1800.0, 7200.0))
    first, second = np.arange(0.0, 3.0, 1.0 / FPS), away + np.arange(0.0, 4.0, 1.0 / FPS)
    times = tuple(float(t) for t in np.concatenate([first, second]))
    gap = 0.5 * (times[len(first) - 1] + away)  # the changes happen while the robot is away
    events = [f"robot away {away / 60:.0f} min"]
    gone = int(rng.integers(n))
    tracks[gone] = replace(tracks[gone], disappear=gap)
    events.append(f"#{gone + 1} taken away")
    for i, tr in enumerate(tracks):
        if i != gone and rng.random() < 0.3:
            o = tr.obj
            to = (o.position[0] + float(rng.uniform(-0.04, 0.04)),
                  o.position[1] + float(rng.uniform(-0.03, 0.03)), o.position[2])  # fmt: skip
            keys = (Keyframe(0.0, o.position, o.yaw), Keyframe(gap, o.position, o.yaw),
                    Keyframe(gap + 1.0, to, o.yaw))  # fmt: skip
            tracks[i] = Track(o, keys)
            events.append(f"#{i + 1} nudged")
    for k in range(int(rng.integers(1, 3))):
        oid = n + 1 + k
        present = [tr.obj for i, tr in enumerate(tracks[:n]) if i != gone]
        if k == 0 and present and rng.random() < 0.6:
            src = present[int(rng.integers(len(present)))]
            xy = placer.place(src.category, away_from=src.position[:2], min_distance=0.15)
            newcomer = replace(src, object_id=oid, position=_on_table(table, src, xy))
            events.append(f"#{oid} a twin of #{src.object_id} appears")
        else:
            cat = TABLE_CATEGORIES[int(rng.integers(len(TABLE_CATEGORIES)))]
            newcomer = _obj(oid, cat, table, placer.place(cat), rng)
            events.append(f"#{oid} ({cat}) appears")
        tracks.append(Track(newcomer, appear=gap))
    sequence = GappedSequence(
        tuple(tracks), duration=times[-1], fps=FPS, table=table, camera=default_camera(),
        frame_times=times,
    )  # fmt: skip
    return Scenario("revisit", seed, sequence, tuple(events))


HARD_BUILDERS: Final = {
    "replaced_lookalike": replaced_lookalike,
    "moved_lookalike": moved_lookalike,
    "long_absence": long_absence,
    "class_flicker": class_flicker,
    "clutter": clutter,
    "moved_far": moved_far,
    "revisit": revisit,
}

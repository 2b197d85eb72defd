"""Ground-truth scenario sequences for anchoring: the seed's hard cases, randomised by a seed.

Every scenario is a :class:`~anchoring.sim.scenes.sequence.Sequence` of the synthetic
table-top scenes (object ids are the ground-truth identities) plus a name and the list of
its events. Builders are deterministic for a given seed.

=============  ===============================================================================
name           what happens
=============  ===============================================================================
twins          a mug stands on the table; an identical mug is put down while the first is in
               view; later the first slides a little. Only position tells them apart.
leave_return   an object is taken out of view and put back at the same place.
moved_unseen   an object is taken out of view and put back elsewhere on the table.
replaced       an object is taken away; one of another class, or of the same class in
               another colour, is put down where it stood.
swapped        two different objects swap places while out of view.
lighting       the light changes colour and strength twice (colour histograms shift).
mixed          a random mix: a slide, a leave-and-return, a late newcomer, a light change,
               while the camera pans a little.
pan            the camera sweeps over a crowded table: objects leave and enter the view at
               its edges, partly visible; one object is moved while out of view.
=============  ===============================================================================

The harder families are in :mod:`anchoring.sim.scenarios.hard`, and every family is
registered in :mod:`anchoring.sim.scenarios.families`.

Objects out of view are parked far to the side of the camera (:data:`OFF_VIEW`), so the
renderer skips them and the ground truth reports 0 visible pixels.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Final

import numpy as np

from anchoring.perception.frame import Intrinsics
from anchoring.sim.scenarios.confusion import ConfusionModel
from anchoring.sim.scenes import (
    CATALOG,
    Camera,
    Keyframe,
    Lighting,
    Scene,
    SceneObject,
    Sequence,
    Table,
    Track,
    make_object,
)
from anchoring.sim.scenes.objects import Vec3

OFF_VIEW: Final[Vec3] = (4.0, 0.0, 0.9)
RESOLUTION: Final = (320, 240)  # a decimated Kinect: rendering + perception ≈ 80 ms a frame
FPS: Final = 5.0
DURATION_S: Final = 8.0
TABLE_CATEGORIES: Final = tuple(c for c in CATALOG if c != "hand")
_X_RANGE: Final = 0.55  # |x| on the table that the camera sees well
_Y_RANGE: Final = (-0.25, 0.3)
_GAP: Final = 0.05
_STEP: Final = 0.01  # keyframes this close make a jump (taken away / put down)


@dataclass(frozen=True, slots=True)
class PanningSequence(Sequence):
    """A sequence whose camera moves sideways: ``pan`` = (t, x offset) keyframes, linear.

    The camera and the point it looks at shift by the same offset along world x (a robot
    base moving along the table), so the view sweeps over the table.
    """

    pan: tuple[tuple[float, float], ...] = field(default=())

    def camera_at(self, t: float) -> Camera:
        if not self.pan:
            return self.camera
        ts = [k[0] for k in self.pan]
        dx = float(np.interp(t, ts, [k[1] for k in self.pan]))
        c = self.camera
        return replace(
            c,
            position=(c.position[0] + dx, c.position[1], c.position[2]),
            look_at=(c.look_at[0] + dx, c.look_at[1], c.look_at[2]),
        )

    def scene_at(self, t: float) -> Scene:
        return replace(Sequence.scene_at(self, t), camera=self.camera_at(t))


@dataclass(frozen=True, slots=True)
class Scenario:
    """A named, seeded sequence with ground truth (object ids are identities)."""

    name: str
    seed: int
    sequence: Sequence
    events: tuple[str, ...] = ()
    confusion: ConfusionModel | None = None  # the CNN's noise, when not the default one

    @property
    def key(self) -> str:
        return f"{self.name}-{self.seed}"

    def categories(self) -> dict[int, str]:
        """Object id → class symbol."""
        return {tr.obj.object_id: tr.obj.category for tr in self.sequence.tracks}


def default_camera(resolution: tuple[int, int] = RESOLUTION) -> Camera:
    return Camera(intrinsics=Intrinsics.kinect(*resolution))


class _Placer:
    """Non-overlapping random places on the table top."""

    def __init__(
        self,
        rng: np.random.Generator,
        table: Table,
        x_range: float = _X_RANGE,
        *,
        y_range: tuple[float, float] = _Y_RANGE,
        gap: float = _GAP,
    ) -> None:
        self.rng = rng
        self.table = table
        self.x_range = x_range
        self.y_range = y_range
        self.gap = gap
        self.placed: list[tuple[float, float, float]] = []

    def place(
        self,
        category: str,
        *,
        away_from: tuple[float, float] | None = None,
        min_distance: float = 0.0,
    ) -> tuple[float, float]:
        e = CATALOG[category]
        r = 0.5 * math.hypot(e.size[0], e.size[1])
        best: tuple[float, float] = (0.0, 0.0)
        for _ in range(400):
            x = float(self.rng.uniform(-self.x_range, self.x_range))
            y = float(self.rng.uniform(*self.y_range))
            free = all(math.hypot(x - px, y - py) > r + pr + self.gap for px, py, pr in self.placed)
            far = (
                away_from is None or math.hypot(x - away_from[0], y - away_from[1]) >= min_distance
            )
            best = (x, y)
            if free and far:
                break
        self.placed.append((*best, r))
        return best

    def release(self, xy: tuple[float, float]) -> None:
        self.placed = [p for p in self.placed if (p[0], p[1]) != xy]


def _obj(
    oid: int, category: str, table: Table, xy: tuple[float, float], rng: np.random.Generator
) -> SceneObject:
    return make_object(oid, category, table, xy[0], xy[1], yaw=float(rng.uniform(0, math.pi)))


def _static(obj: SceneObject) -> Track:
    return Track(obj)


def _on_table(table: Table, obj: SceneObject, xy: tuple[float, float]) -> Vec3:
    return table.on_top(xy[0], xy[1], obj.size[2])


def _away_and_back(obj: SceneObject, leave: float, back: float, back_at: Vec3) -> Track:
    """Taken out of view at ``leave``, put down at ``back_at`` at ``back``."""
    keys = (
        Keyframe(0.0, obj.position, obj.yaw),
        Keyframe(leave, obj.position, obj.yaw),
        Keyframe(leave + _STEP, OFF_VIEW, obj.yaw),
        Keyframe(back - _STEP, OFF_VIEW, obj.yaw),
        Keyframe(back, back_at, obj.yaw),
    )
    return Track(obj, keys)


def _background(
    rng: np.random.Generator,
    placer: _Placer,
    *,
    table: Table,
    first_id: int,
    n: int,
    exclude: tuple[str, ...] = (),
) -> list[Track]:
    cats = [c for c in TABLE_CATEGORIES if c not in exclude]
    tracks = []
    for i in range(n):
        cat = cats[int(rng.integers(len(cats)))]
        tracks.append(_static(_obj(first_id + i, cat, table, placer.place(cat), rng)))
    return tracks


def _sequence(
    tracks: list[Track],
    table: Table,
    *,
    lighting_changes: tuple[tuple[float, Lighting], ...] = (),
    pan: tuple[tuple[float, float], ...] = (),
) -> Sequence:
    common = {"duration": DURATION_S, "fps": FPS, "table": table, "camera": default_camera()}
    if pan:
        return PanningSequence(tuple(tracks), lighting_changes=lighting_changes, pan=pan, **common)  # type: ignore[arg-type]
    return Sequence(tuple(tracks), lighting_changes=lighting_changes, **common)  # type: ignore[arg-type]


def twins(seed: int) -> Scenario:
    """Two identical mugs; the second is put down while the first is in view."""
    rng = np.random.default_rng([seed, 1])
    table = Table()
    placer = _Placer(rng, table)
    cat = str(rng.choice(["coffee_mug", "cup", "apple", "beer_bottle"]))
    xy1 = placer.place(cat)
    xy2 = placer.place(cat, away_from=xy1, min_distance=0.15)
    first = _obj(1, cat, table, xy1, rng)
    second = replace(first, object_id=2, position=_on_table(table, first, xy2))
    t_add = float(rng.uniform(1.6, 3.0))
    t_slide = float(rng.uniform(4.5, 5.5))
    slide_to = (xy1[0] + float(rng.uniform(-0.06, 0.06)), xy1[1] + float(rng.uniform(-0.05, 0.05)))
    track1 = Track(
        first,
        (
            Keyframe(0.0, first.position, first.yaw),
            Keyframe(t_slide, first.position, first.yaw),
            Keyframe(t_slide + 1.0, _on_table(table, first, slide_to), first.yaw),
        ),
    )
    track2 = Track(second, appear=t_add)
    tracks = [
        track1,
        track2,
        *_background(rng, placer, table=table, first_id=3, n=int(rng.integers(2, 4))),
    ]
    events = (
        f"{cat}: #2 put down at t={t_add:.1f}s beside #1 (in view)",
        f"#1 slides {math.dist(xy1, slide_to) * 100:.0f} cm at t={t_slide:.1f}s",
    )
    return Scenario("twins", seed, _sequence(tracks, table), events)


def leave_return(seed: int) -> Scenario:
    """An object leaves the field of view and comes back to the same place."""
    rng = np.random.default_rng([seed, 2])
    table = Table()
    placer = _Placer(rng, table)
    cat = TABLE_CATEGORIES[int(rng.integers(len(TABLE_CATEGORIES)))]
    xy = placer.place(cat)
    obj = _obj(1, cat, table, xy, rng)
    leave = float(rng.uniform(1.0, 2.5))
    back = leave + float(rng.uniform(2.0, 4.0))
    tracks = [
        _away_and_back(obj, leave, back, obj.position),
        *_background(rng, placer, table=table, first_id=2, n=int(rng.integers(3, 6))),
    ]
    return Scenario(
        "leave_return",
        seed,
        _sequence(tracks, table),
        (f"{cat} #1 out of view {leave:.1f}-{back:.1f}s, back at the same place",),
    )


def _subject_among_others(
    rng: np.random.Generator, table: Table, placer: _Placer
) -> tuple[str, tuple[float, float], SceneObject, list[Track]]:
    """Object #1 of a random class, and 3-5 others (#2...) of other classes."""
    cat = TABLE_CATEGORIES[int(rng.integers(len(TABLE_CATEGORIES)))]
    xy = placer.place(cat)
    obj = _obj(1, cat, table, xy, rng)
    others = _background(
        rng, placer, table=table, first_id=2, n=int(rng.integers(3, 6)), exclude=(cat,)
    )
    return cat, xy, obj, others


def moved_unseen(seed: int) -> Scenario:
    """An object leaves the field of view and is put back elsewhere."""
    rng = np.random.default_rng([seed, 3])
    table = Table()
    placer = _Placer(rng, table)
    cat, xy, obj, others = _subject_among_others(rng, table, placer)
    placer.release(xy)
    new_xy = placer.place(cat, away_from=xy, min_distance=0.25)
    leave = float(rng.uniform(1.0, 2.5))
    back = leave + float(rng.uniform(2.0, 4.0))
    tracks = [_away_and_back(obj, leave, back, _on_table(table, obj, new_xy)), *others]
    moved = math.dist(xy, new_xy) * 100
    return Scenario(
        "moved_unseen",
        seed,
        _sequence(tracks, table),
        (f"{cat} #1 out of view {leave:.1f}-{back:.1f}s, back {moved:.0f} cm away",),
    )


def replaced(seed: int) -> Scenario:
    """An object is taken away and another is put down where it stood: of another class
    (even seeds), or of the same class in another colour (odd seeds). The newcomer is a new
    object: it must get an anchor of its own."""
    rng = np.random.default_rng([seed, 8])
    table = Table()
    placer = _Placer(rng, table)
    first = TABLE_CATEGORIES[int(rng.integers(len(TABLE_CATEGORIES)))]
    xy = placer.place(first)
    gone = _obj(1, first, table, xy, rng)
    if seed % 2 == 0:
        second = str(rng.choice([c for c in TABLE_CATEGORIES if c != first]))
        newcomer = _obj(2, second, table, xy, rng)
        what = f"a {second}"
    else:
        base = CATALOG[first].color
        # Hue rotated by a third of the circle: as far from the first as a colour gets.
        color = (base[2], base[0], base[1]) if len(set(base)) > 1 else (200, 40, 40)
        newcomer = make_object(2, first, table, xy[0], xy[1], yaw=gone.yaw, color=color)
        what = f"a {first} of colour {color}"
    others = _background(
        rng, placer, table=table, first_id=3, n=int(rng.integers(2, 5)), exclude=(first,)
    )
    leave = float(rng.uniform(1.0, 2.5))
    back = leave + float(rng.uniform(1.0, 3.0))
    tracks = [
        Track(gone, disappear=leave),
        Track(newcomer, appear=back),
        *others,
    ]
    return Scenario(
        "replaced",
        seed,
        _sequence(tracks, table),
        (f"{first} #1 taken away at {leave:.1f}s; {what} (#2) put there at {back:.1f}s",),
    )


def swapped(seed: int) -> Scenario:
    """Two different objects are taken out of view together and put back in each other's
    places: only appearance tells which is which (location says the opposite)."""
    rng = np.random.default_rng([seed, 9])
    table = Table()
    placer = _Placer(rng, table)
    first, second = (str(c) for c in rng.choice(TABLE_CATEGORIES, size=2, replace=False))
    xy1 = placer.place(first)
    xy2 = placer.place(second, away_from=xy1, min_distance=0.2)
    a, b = _obj(1, first, table, xy1, rng), _obj(2, second, table, xy2, rng)
    others = _background(
        rng, placer, table=table, first_id=3, n=int(rng.integers(2, 5)), exclude=(first, second)
    )
    leave = float(rng.uniform(1.0, 2.5))
    back = leave + float(rng.uniform(1.5, 3.5))
    tracks = [
        _away_and_back(a, leave, back, _on_table(table, a, xy2)),
        _away_and_back(b, leave, back, _on_table(table, b, xy1)),
        *others,
    ]
    apart = math.dist(xy1, xy2) * 100
    return Scenario(
        "swapped",
        seed,
        _sequence(tracks, table),
        (f"{first} #1 and {second} #2, {apart:.0f} cm apart, swapped out of view "
         f"{leave:.1f}-{back:.1f}s",),
    )  # fmt: skip


def _light(rng: np.random.Generator) -> Lighting:
    tint = tuple(float(v) for v in rng.uniform(0.75, 1.2, size=3))
    return Lighting(
        direction=(float(rng.uniform(-0.6, 0.6)), -0.5, 1.0),
        ambient=float(rng.uniform(0.3, 0.55)),
        intensity=float(rng.uniform(0.4, 0.75)),
        tint=(tint[0], tint[1], tint[2]),
    )


def lighting(seed: int) -> Scenario:
    """The light changes colour and strength twice while objects stay or slide."""
    rng = np.random.default_rng([seed, 4])
    table = Table()
    placer = _Placer(rng, table)
    tracks = _background(rng, placer, table=table, first_id=1, n=int(rng.integers(4, 7)))
    obj = tracks[0].obj
    to = (obj.position[0] + float(rng.uniform(-0.1, 0.1)), obj.position[1], obj.position[2])
    tracks[0] = Track(
        obj, (Keyframe(0.0, obj.position, obj.yaw), Keyframe(DURATION_S, to, obj.yaw))
    )
    t1, t2 = float(rng.uniform(1.5, 3.0)), float(rng.uniform(4.5, 6.0))
    changes = ((t1, _light(rng)), (t2, _light(rng)))
    return Scenario(
        "lighting",
        seed,
        _sequence(tracks, table, lighting_changes=changes),
        (f"light changes at t={t1:.1f}s and t={t2:.1f}s", "#1 slides slowly"),
    )


def mixed(seed: int) -> Scenario:
    """A random mix of the hard cases in one sequence."""
    rng = np.random.default_rng([seed, 5])
    table = Table()
    placer = _Placer(rng, table)
    n = int(rng.integers(4, 7))
    tracks = _background(rng, placer, table=table, first_id=1, n=n)
    events: list[str] = []
    # a slide
    obj = tracks[0].obj
    t0 = float(rng.uniform(0.5, 3.0))
    to = (
        obj.position[0] + float(rng.uniform(-0.12, 0.12)),
        obj.position[1] + float(rng.uniform(-0.08, 0.08)),
        obj.position[2],
    )
    tracks[0] = Track(
        obj,
        (
            Keyframe(0.0, obj.position, obj.yaw),
            Keyframe(t0, obj.position, obj.yaw),
            Keyframe(t0 + 1.5, to, obj.yaw),
        ),
    )
    events.append(f"#1 slides at t={t0:.1f}s")
    # away and back (same place or elsewhere)
    obj = tracks[1].obj
    leave = float(rng.uniform(1.0, 3.0))
    back = leave + float(rng.uniform(1.5, 3.5))
    xy = (obj.position[0], obj.position[1])
    if rng.random() < 0.5:
        placer.release(xy)
        xy = placer.place(obj.category, away_from=xy, min_distance=0.2)
        events.append(f"#2 away {leave:.1f}-{back:.1f}s, back elsewhere")
    else:
        events.append(f"#2 away {leave:.1f}-{back:.1f}s, back at the same place")
    tracks[1] = _away_and_back(obj, leave, back, _on_table(table, obj, xy))
    # a newcomer, sometimes a twin of an object on the table
    if rng.random() < 0.5:
        src = tracks[int(rng.integers(2, n))].obj
        nxy = placer.place(
            src.category, away_from=(src.position[0], src.position[1]), min_distance=0.15
        )
        newcomer = replace(src, object_id=n + 1, position=_on_table(table, src, nxy))
        events.append(f"#{n + 1} a twin of #{src.object_id} appears")
    else:
        cat = TABLE_CATEGORIES[int(rng.integers(len(TABLE_CATEGORIES)))]
        newcomer = _obj(n + 1, cat, table, placer.place(cat), rng)
        events.append(f"#{n + 1} ({cat}) appears")
    t_new = float(rng.uniform(2.0, 5.0))
    tracks.append(Track(newcomer, appear=t_new))
    changes: tuple[tuple[float, Lighting], ...] = ()
    if rng.random() < 0.5:
        t_light = float(rng.uniform(2.0, 6.0))
        changes = ((t_light, _light(rng)),)
        events.append(f"light changes at t={t_light:.1f}s")
    amp = float(rng.uniform(0.05, 0.2))
    period = float(rng.uniform(4.0, 8.0))
    pan_keys = tuple(
        (float(t), amp * math.sin(2 * math.pi * t / period))
        for t in np.arange(0.0, DURATION_S + 0.5, 0.5)
    )
    events.append(f"camera pans ±{amp * 100:.0f} cm")
    sequence = _sequence(tracks, table, lighting_changes=changes, pan=pan_keys)
    return Scenario("mixed", seed, sequence, tuple(events))


def pan(seed: int) -> Scenario:
    """The camera sweeps over a crowded table; one object is moved while out of view."""
    rng = np.random.default_rng([seed, 6])
    table = Table(size=(2.4, 1.0))
    placer = _Placer(rng, table, x_range=1.0)
    n = int(rng.integers(7, 11))
    tracks = _background(rng, placer, table=table, first_id=1, n=n)
    amp = float(rng.uniform(0.35, 0.5))
    sweep = float(rng.choice([-1.0, 1.0]))
    pan_keys = ((0.0, -sweep * amp), (DURATION_S / 2, sweep * amp), (DURATION_S, -sweep * amp))
    # an object on the side the camera leaves first is moved while unseen
    side = [tr for tr in tracks if tr.obj.position[0] * sweep < -0.3]
    events = [f"camera sweeps ±{amp * 100:.0f} cm"]
    if side:
        tr = side[0]
        obj = tr.obj
        xy = (obj.position[0], obj.position[1])
        placer.release(xy)
        new_xy = placer.place(obj.category, away_from=xy, min_distance=0.15)
        new_xy = (float(np.clip(new_xy[0], xy[0] - 0.4, xy[0] + 0.4)), new_xy[1])
        t_move = DURATION_S / 2
        keys = (
            Keyframe(0.0, obj.position, obj.yaw),
            Keyframe(t_move, obj.position, obj.yaw),
            Keyframe(t_move + _STEP, _on_table(table, obj, new_xy), obj.yaw),
        )
        tracks[tracks.index(tr)] = Track(obj, keys)
        events.append(
            f"#{obj.object_id} moved {math.dist(xy, new_xy) * 100:.0f} cm at "
            f"t={t_move:.1f}s, out of view"
        )
    return Scenario("pan", seed, _sequence(tracks, table, pan=pan_keys), tuple(events))


BASE_BUILDERS: Final[dict[str, Callable[[int], Scenario]]] = {
    "twins": twins,
    "leave_return": leave_return,
    "moved_unseen": moved_unseen,
    "replaced": replaced,
    "swapped": swapped,
    "lighting": lighting,
    "mixed": mixed,
    "pan": pan,
}

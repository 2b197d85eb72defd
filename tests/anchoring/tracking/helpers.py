"""Helpers of the tracker tests: anchors with a history of observations, frames in order."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from anchoring.management.tracking import TrackEstimate, TrackFrame
from anchoring.model import Anchor, AnchorState, Observation, Vec3
from anchoring.tracking import AnchorTracker, TrackingBelief, TrackingHypothesis

T0 = 1_700_000_000.0
DT = 0.1  # 10 frames/s
TABLE_Z = 0.75
CUP = (0.09, 0.09, 0.11)
BALL = (0.066, 0.066, 0.066)
HAND = (0.13, 0.13, 0.10)
MUG = (0.08, 0.08, 0.095)


def on_table(x: float, y: float, extent: Vec3, lift: float = 0.0) -> Vec3:
    return (x, y, TABLE_Z + lift + 0.5 * extent[2])


@dataclass
class Scene:
    """Anchors as the manager hands them over: observed ones get a new observation each
    frame, unobserved ones keep their state (updated from the tracker's estimates)."""

    tracker: AnchorTracker
    anchors: dict[str, Anchor] = field(default_factory=dict)
    t: float = T0
    log: list[list[TrackEstimate]] = field(default_factory=list)

    def frame(
        self,
        seen: Mapping[str, Vec3],
        *,
        new: Mapping[str, tuple[str, Vec3, Vec3]] | None = None,
        dt: float = DT,
    ) -> dict[str, TrackEstimate]:
        """One frame: ``seen`` symbol → position (extents kept); ``new`` symbol → (colour,
        extent, position) acquired now. Returns the estimates by symbol."""
        self.t += dt
        observed: dict[str, Anchor] = {}
        for symbol, position in seen.items():
            a = self.anchors[symbol]
            obs = Observation(self.t, position, AnchorState.OBSERVED, a.extent)
            a = a.observe(obs, history_limit=64)
            if a.tracking is not None:
                a = a.replace(tracking=None)
            self.anchors[symbol] = observed[symbol] = a
        for symbol, (color, extent, position) in (new or {}).items():
            self.anchors[symbol] = observed[symbol] = make_anchor(
                symbol, position, extent, color=color, t=self.t, sightings=1
            )
        unobserved = [
            a
            for s, a in self.anchors.items()
            if s not in observed and a.state is not AnchorState.LOST
        ]
        estimates = self.tracker.track(
            TrackFrame(self.t, observed, tuple(unobserved), frozenset(new or ()))
        )
        self.log.append(list(estimates))
        for est in estimates:
            a = self.anchors[est.symbol]
            position = est.position if est.position is not None else a.position
            obs = Observation(self.t, position, est.state, None)
            a = a.observe(obs, history_limit=64, tracking=est.belief)
            self.anchors[est.symbol] = a
        return {e.symbol: e for e in estimates}

    def run(self, n: int, seen: Callable[[int], Mapping[str, Vec3]]) -> None:
        """``n`` frames; ``seen(k)`` gives frame k's observed positions."""
        for k in range(n):
            self.frame(seen(k))

    def state(self, symbol: str) -> AnchorState:
        return self.anchors[symbol].state

    def tracking(self, symbol: str) -> TrackingBelief:
        belief = self.anchors[symbol].tracking
        assert belief is not None, f"{symbol} has no tracking belief"
        return belief


def make_anchor(
    symbol: str,
    position: Vec3,
    extent: Vec3,
    *,
    color: str = "blue",
    t: float = T0,
    sightings: int = 10,
    velocity: tuple[float, float] = (0.0, 0.0),
) -> Anchor:
    """An anchor observed ``sightings`` times up to ``t`` (moving at ``velocity``)."""
    history = tuple(
        Observation(
            t - k * DT,
            (position[0] - velocity[0] * k * DT, position[1] - velocity[1] * k * DT, position[2]),
            AnchorState.OBSERVED,
            extent,
        )
        for k in reversed(range(sightings))
    )
    return Anchor(
        symbol=symbol,
        category=symbol.rsplit("-", 1)[0],
        synset=symbol.rsplit("-", 1)[0] + ".n.01",
        color=color,
        size="small",
        created=t - sightings * DT,
        last_seen=t,
        position=position,
        extent=extent,
        history=history,
    )


def hypotheses(scene: Scene, symbol: str) -> tuple[TrackingHypothesis, ...]:
    return scene.tracking(symbol).hypotheses

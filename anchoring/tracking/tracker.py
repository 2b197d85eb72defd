"""The relational tracker of unobserved anchors (loosely coupled with anchoring, §5.2.2-5.3).

:class:`AnchorTracker` implements the management layer's *track* hook
(:class:`~anchoring.management.tracking.Tracker`). Every frame, after matching:

1. anchors perceived again drop their beliefs (re-acquisition used the tracked position);
2. an anchor that just stopped being perceived gets a :class:`~anchoring.tracking.belief.Belief`:
   a *free* hypothesis (it stays, or coasts on with the velocity it was last seen with) and
   one *contact* hypothesis per observed object that covers it (a cup put over the ball, a
   hand closed over the apple), weighted by how well it covers it;
3. **predict**: contact hypotheses move with their reference (its observation, or its own
   belief if it is hidden too: a ball in a cup behind another cup), free ones coast; spreads
   grow (with the speed for free ones);
4. **update** with negative evidence (:mod:`~anchoring.tracking.evidence`): a hypothesis
   whose position is in view and not covered by anything loses weight as
   ``exp(-dt / gone_tau_s)`` (the object would have been seen there); covered or out of view
   ones keep theirs. The belief's *confidence* takes the same loss and decays slowly with
   time; weights are renormalised;
5. **capture**: a free hypothesis that an observed object comes to cover splits off a
   contact one (a hand picks up what was hidden); **identity mixing**: when two look-alike
   references are seen close together, the chance that anchoring swapped their identities
   (from their constant-velocity predictions) moves that share of weight between them;
6. **lost**: confidence below ``lost_confidence`` (looked for and not there, or forgotten)
   or the best hypothesis spread beyond ``lost_sigma`` (its carrier left the view): the
   anchor ends as :attr:`~anchoring.model.AnchorState.LOST` and its belief is dropped.

Estimates go back to the manager only when something changed (the position by a
centimetre, a weight by 0.02, the confidence by 0.05): a still, hidden object costs no
writes. The estimated position is the best hypothesis' mean (never the mixture mean, which
could lie between two cups).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from anchoring.management.tracking import TrackEstimate, TrackFrame
from anchoring.model import Anchor, AnchorState, Vec3
from anchoring.tracking.belief import (
    Belief,
    Hypothesis,
    LostReason,
    Relation,
    lost_belief,
    stored_belief,
)
from anchoring.tracking.evidence import (
    CoverConfig,
    ObservedSet,
    View,
    look_alike,
    observed_velocity,
    same_look,
)


@dataclass(frozen=True, slots=True)
class TrackerConfig:
    """Settings of :class:`AnchorTracker` (metres, seconds).

    Attributes:
        cover: geometry of the cover and view tests.
        spawn_window_s: an anchor gets a belief when it stops being perceived: if it was
            last perceived this recently (one not seen for longer, say loaded from the
            database, is left as it is).
        contact_threshold: contact score from which an object counts as covering from above.
        side_threshold: side score (at most 0.5) from which an object counts as hiding.
        free_prior: weight left to the free hypothesis when something covers the anchor as
            it vanishes (the rest goes to the coverers).
        capture_share: weight a free hypothesis hands to an object that comes to cover it.
        gone_tau_s: in view and uncovered, a hypothesis' weight e-folds in this time (the view
            known from a camera frustum).
        gone_tau_estimated_s: the same when the view is estimated from the perceived anchors
            (the edge of the view is uncertain: an object just out of it looks "in view").
        forget_tau_s: confidence e-folds in this time whatever happens.
        lost_confidence, lost_sigma: an anchor is lost below / beyond these.
        prune: hypotheses lighter than this are dropped.
        max_hypotheses: kept per anchor.
        sigma0: spread of a new hypothesis.
        q_static, q_contact: growth of the variance (m²/s) of free / contact hypotheses.
        velocity_tau_s: a free hypothesis' velocity fades with this time constant.
        min_speed: slower last-seen motion counts as standing still.
        unknown_speed: how fast an anchor held up in the air (a hand, or what it lifts) may be
            moving when its motion is not known (seen in fewer than 3 frames, or not on a
            steady course; half of it when it is): its spread grows with this.
        succession_gate: a new look-alike anchor this near (plus the spread) to where a
            hidden reference should be takes over its contact hypotheses (anchoring gave a
            moving cup a new symbol while the ball was under it).
        floating_height: an anchor whose bottom is this far above the median bottom of the
            observed ones is held up (not resting): its motion is unknown.
        neighbour_radius: anchors perceived this near a vanishing one, in its last frame,
            tell whether its place is still in view (co-visibility: a camera that turned
            away loses them too).
        replace_gate: a new look-alike of the anchor itself this near its believed
            position ends the belief (``replaced``, with the new symbol as ``successor``).
        carried_distance: a contact hypothesis is *carried* once its reference moved this far.
        mix_radius: look-alike references closer than this are checked for a swap.
        mix_min: smaller swap probabilities are ignored.
        emit_position, emit_weight, emit_confidence: change needed to send a new estimate.
    """

    cover: CoverConfig = field(default_factory=CoverConfig)
    spawn_window_s: float = 2.0
    contact_threshold: float = 0.3
    side_threshold: float = 0.15
    free_prior: float = 0.25
    capture_share: float = 0.5
    gone_tau_s: float = 0.4
    gone_tau_estimated_s: float = 1.0
    forget_tau_s: float = 300.0
    lost_confidence: float = 0.05
    lost_sigma: float = 0.35
    prune: float = 0.02
    max_hypotheses: int = 4
    sigma0: float = 0.015
    q_static: float = 1e-4
    q_contact: float = 2.5e-4
    velocity_tau_s: float = 0.6
    min_speed: float = 0.05
    unknown_speed: float = 0.3
    floating_height: float = 0.05
    neighbour_radius: float = 0.6
    succession_gate: float = 0.12
    replace_gate: float = 0.06
    carried_distance: float = 0.05
    mix_radius: float = 0.3
    mix_min: float = 0.01
    emit_position: float = 0.01
    emit_weight: float = 0.02
    emit_confidence: float = 0.05

    def __post_init__(self) -> None:
        if not 0.0 < self.free_prior <= 1.0 or not 0.0 <= self.capture_share < 1.0:
            raise ValueError("free_prior must be in (0, 1], capture_share in [0, 1)")
        taus = (self.gone_tau_s, self.gone_tau_estimated_s, self.forget_tau_s, self.velocity_tau_s)
        if min(taus) <= 0:
            raise ValueError("time constants must be positive")
        if self.max_hypotheses < 1:
            raise ValueError("max_hypotheses must be >= 1")


@dataclass(slots=True)
class TrackerStats:
    """Counters since the tracker was made."""

    frames: int = 0
    beliefs_started: int = 0
    reacquired: int = 0
    lost: int = 0
    estimates: int = 0
    seconds: float = 0.0
    last_seconds: float = 0.0
    last_beliefs: int = 0


_AT, _BEHIND = Relation.AT, Relation.BEHIND  # enum member lookups cost in the hot loop
_MOVED = 0.05  # m: a neighbour seen this far from where it stood has moved


@dataclass(frozen=True, slots=True)
class _Evidence:
    """The cover and view tests of one belief's hypotheses (arrays of equal length)."""

    contact: list[float]
    contact_by: list[int]
    side: list[float]
    side_by: list[int]
    in_view: list[bool]
    authoritative: bool = False  # in_view comes from the camera, not an estimate


@dataclass(frozen=True, slots=True)
class _Ref:
    x: float
    y: float
    sigma: float


class AnchorTracker:
    """Relational multi-hypothesis tracking of unobserved anchors (module docs).

    Args:
        config: settings.
        view_at: optional source of the sensor's view at a frame time (a camera frustum);
            without it the view is estimated from where anchors are being perceived.

    Not thread-safe: the manager calls :meth:`track` once per frame under its lock.
    """

    def __init__(
        self,
        config: TrackerConfig | None = None,
        *,
        view_at: Callable[[float], View | None] | None = None,
    ) -> None:
        self.config = config or TrackerConfig()
        self.view_at = view_at
        self.stats = TrackerStats()
        self._beliefs: dict[str, Belief] = {}
        self._obs: ObservedSet | None = None
        self._resolving: set[str] = set()
        self._swap_cache: dict[tuple[str, str], float] = {}
        self._swaps: dict[str, list[tuple[str, float]]] = {}
        self._current: Mapping[str, Anchor] = {}
        self._acquired: list[Anchor] = []

    # -- reading -------------------------------------------------------------------------

    def beliefs(self) -> Mapping[str, Belief]:
        """The current beliefs by symbol (do not modify)."""
        return self._beliefs

    # -- the hook ------------------------------------------------------------------------

    def track(self, frame: TrackFrame) -> Sequence[TrackEstimate]:
        """Update the beliefs with one frame; estimates for the anchors that changed."""
        start = time.perf_counter()
        t = frame.t
        obs = ObservedSet(frame.observed, self.config.cover)
        self._obs = obs
        self._swap_cache = {}
        self._swaps = {}
        for symbol in frame.observed:
            if self._beliefs.pop(symbol, None) is not None:
                self.stats.reacquired += 1
        current = {a.symbol: a for a in frame.unobserved}
        self._current = current
        self._acquired = [frame.observed[s] for s in frame.acquired if s in frame.observed]
        for symbol in [s for s in self._beliefs if s not in current]:
            del self._beliefs[symbol]  # no longer active: deleted, merged or lost elsewhere
        for anchor in frame.unobserved:
            if anchor.symbol not in self._beliefs:
                belief = self._restore(anchor, t, obs, current)
                if belief is None and t - anchor.last_seen <= self.config.spawn_window_s:
                    belief = self._spawn(anchor, t)
                if belief is None:
                    continue  # not seen for long (loaded, imported): nothing to track
                self._beliefs[anchor.symbol] = belief
                self.stats.beliefs_started += 1
        self._resolving = set()
        for belief in self._beliefs.values():
            self._predict(belief, t)
        estimates = self._update_all(t, obs)
        self._obs = None
        self._current, self._acquired = {}, []
        elapsed = time.perf_counter() - start
        s = self.stats
        s.frames += 1
        s.estimates += len(estimates)
        s.seconds += elapsed
        s.last_seconds = elapsed
        s.last_beliefs = len(self._beliefs)
        return estimates

    # -- new beliefs -----------------------------------------------------------------------

    def _spawn(self, anchor: Anchor, t: float) -> Belief:
        cfg = self.config
        vx, vy = observed_velocity(anchor, t)
        if math.hypot(vx, vy) < cfg.min_speed:
            vx = vy = 0.0
        seen = min(anchor.last_seen, t) if anchor.last_seen > t - 1.0 else t
        sightings = 0
        for o in reversed(anchor.history):
            if o.state is AnchorState.OBSERVED:
                sightings += 1
                if sightings >= 3:
                    break
        # unknown motion: held up in the air (not resting on the support the other objects
        # stand on: a hand, or what it lifts) and seen too briefly to know how it moves, or
        # not moving on a steady course
        floating = self._floating(anchor)
        unknown = cfg.unknown_speed if floating and (sightings < 3 or (vx, vy) == (0, 0)) else 0.0
        if floating and unknown == 0.0:
            unknown = 0.5 * cfg.unknown_speed
        free = Hypothesis(
            Relation.AT, "", 1.0, anchor.position, seen, cfg.sigma0, (vx, vy), unknown
        )
        x, y = anchor.position[0], anchor.position[1]
        neighbours = []
        for symbol, where in self._seen_with(anchor).items():
            d = math.hypot(where[0] - x, where[1] - y)
            if d <= cfg.neighbour_radius:
                w = math.exp(-d / (0.5 * cfg.neighbour_radius))
                neighbours.append((symbol, w, where[0], where[1]))
        neighbours = sorted(neighbours, key=lambda n: -n[1])[:8]  # the nearest say enough
        total = sum(n[1] for n in neighbours)
        neighbours = [(s, w / total, x, y) for s, w, x, y in neighbours]
        # the first update weighs the evidence since the anchor was last seen
        return Belief(
            anchor.symbol,
            anchor.category,
            anchor.color,
            anchor.extent,
            since=t,
            updated=seen,
            hypotheses=[free],
            origin=anchor.position,
            neighbours=tuple(neighbours),
        )

    def _floating(self, anchor: Anchor) -> bool:
        """Whether ``anchor``'s bottom is well above where the observed anchors stand."""
        obs = self._obs
        if obs is None or len(obs) == 0:
            return False
        support = float(np.median(obs.bottom))
        bottom = anchor.position[2] - 0.5 * anchor.extent[2]
        return bottom > support + self.config.floating_height

    def _seen_with(self, anchor: Anchor) -> dict[str, Vec3]:
        """Anchors perceived in the frame where ``anchor`` was last perceived, and where
        they were then: observed ones now, and those that vanished with it."""
        out: dict[str, Vec3] = {}
        t = anchor.last_seen
        obs = self._obs
        candidates = [*(obs.anchors.values() if obs is not None else ()), *self._current.values()]
        for other in candidates:
            if other.symbol == anchor.symbol:
                continue
            for o in reversed(other.history[-8:]):
                if o.t < t - 1e-6:
                    break
                if o.state is AnchorState.OBSERVED and abs(o.t - t) <= 1e-6:
                    out[other.symbol] = o.position
                    break
        return out

    def _restore(
        self, anchor: Anchor, t: float, obs: ObservedSet, current: Mapping[str, Anchor]
    ) -> Belief | None:
        """A belief read back from ``anchor.tracking`` (the tracker restarted)."""
        if anchor.state is not AnchorState.TRACKED:
            return None
        stored = anchor.tracking
        if stored is None or stored.is_lost or not stored.hypotheses:
            return None
        hyps = []
        for s in stored.hypotheses:
            ref = obs.anchors.get(s.of) or current.get(s.of) if s.of else None
            if s.relation in (Relation.UNDER, Relation.IN) and ref is not None:
                # the offset to the reference as it was when the belief was stored
                rx, ry = _position_at(ref, stored.updated)[:2]
                base = (s.position[0] - rx, s.position[1] - ry, s.position[2])
                rx, ry = ref.position[0], ref.position[1]
                hyps.append(Hypothesis(s.relation, s.of, s.p, base, t, s.sigma, ref_start=(rx, ry)))
            else:
                hyps.append(Hypothesis(Relation.AT, "", s.p, s.position, t, s.sigma))
        total = sum(h.weight for h in hyps) or 1.0
        for h in hyps:
            h.weight /= total
        return Belief(
            anchor.symbol,
            anchor.category,
            anchor.color,
            anchor.extent,
            since=stored.since,
            updated=t,
            confidence=stored.confidence,
            hypotheses=hyps,
            origin=_last_observed(anchor),
        )

    # -- predict ---------------------------------------------------------------------------

    def _ref(self, symbol: str, t: float) -> _Ref | None:
        obs = self._obs
        assert obs is not None
        i = obs.index.get(symbol)
        if i is not None:
            return _Ref(float(obs.pos[i, 0]), float(obs.pos[i, 1]), 0.0)
        belief = self._beliefs.get(symbol)
        if belief is None or symbol in self._resolving:
            return None  # unknown now, or a cycle (a in b in a)
        self._predict(belief, t)
        top = belief.top
        return _Ref(top.mean[0], top.mean[1], top.sigma)

    def _predict(self, belief: Belief, t: float) -> None:
        if belief.predicted_at == t:
            return
        cfg = self.config
        self._resolving.add(belief.symbol)
        for h in belief.hypotheses:
            age = max(t - h.t0, 0.0)
            if h.contact:
                ref = self._ref(h.ref, t)
                if ref is not None:
                    h.mean = (ref.x + h.base[0], ref.y + h.base[1], h.base[2])
                    h.sigma = math.sqrt(h.sigma0**2 + cfg.q_contact * age + ref.sigma**2)
                    moved = math.hypot(ref.x - h.ref_start[0], ref.y - h.ref_start[1])
                    h.carried = h.carried or moved >= cfg.carried_distance
                    continue
                if h.carried:
                    h.weight = 0.0  # carried off by what is now lost: gone with it
                    continue
                # the container is gone from view and memory: the object stays where it was
                # last believed to be, less precisely
                h.become_free()
                h.base = h.mean
                h.t0, h.sigma0, h.velocity = t, h.sigma + 0.05, (0.0, 0.0)
                age = 0.0
            vx, vy = h.velocity
            tau = cfg.velocity_tau_s
            f = tau * (1.0 - math.exp(-age / tau))
            h.mean = (h.base[0] + vx * f, h.base[1] + vy * f, h.base[2])
            travel = (math.hypot(vx, vy) + h.speed_sigma) * age
            h.sigma = math.sqrt(h.sigma0**2 + cfg.q_static * age + travel**2)
        belief.predicted_at = t
        self._resolving.discard(belief.symbol)

    # -- update ----------------------------------------------------------------------------

    def _update_all(self, t: float, obs: ObservedSet) -> list[TrackEstimate]:
        beliefs = list(self._beliefs.values())
        pairs = [(b, h) for b in beliefs for h in b.hypotheses]
        means = np.array([h.mean for _, h in pairs], dtype=np.float64).reshape(-1, 3)
        halves = 0.5 * np.array([b.extent for b, _ in pairs], dtype=np.float64).reshape(-1, 3)
        c_s, c_i, s_s, s_i = obs.cover(means, halves)
        view = self.view_at(t) if self.view_at is not None else None
        seen = view.in_view(means) if view is not None else obs.in_view(means[:, :2])
        # plain lists: the per-hypothesis loop below reads them one value at a time
        cs, ci, ss, si = c_s.tolist(), c_i.tolist(), s_s.tolist(), s_i.tolist()
        in_view = seen.tolist()
        estimates: list[TrackEstimate] = []
        k = 0
        for b in beliefs:
            n = len(b.hypotheses)
            e = k + n
            ev = _Evidence(cs[k:e], ci[k:e], ss[k:e], si[k:e], in_view[k:e], view is not None)
            est = self._update(b, t, obs, ev)
            k += n
            if est is not None:
                estimates.append(est)
                if est.state is AnchorState.LOST:
                    del self._beliefs[b.symbol]
                    self.stats.lost += 1
        return estimates

    def _update(
        self,
        b: Belief,
        t: float,
        obs: ObservedSet,
        ev: _Evidence,
    ) -> TrackEstimate | None:
        cfg = self.config
        cs, ci, ss, si, in_view = ev.contact, ev.contact_by, ev.side, ev.side_by, ev.in_view
        dt = max(t - b.updated, 0.0)
        tau = cfg.gone_tau_s if ev.authoritative else cfg.gone_tau_estimated_s
        gone = math.exp(-dt / tau)
        kept = 0.0
        coverers: list[tuple[Hypothesis, int]] = []
        seen_with = None if ev.authoritative else self._covisible(b, obs)
        for i, h in enumerate(b.hypotheses):
            # how likely the sensor covers the spot: co-visibility near where it vanished
            near_origin = math.dist(h.mean[:2], b.origin[:2]) <= 0.15
            p_view = seen_with if near_origin and seen_with is not None else float(in_view[i])
            contact = cs[i] >= cfg.contact_threshold
            side = ss[i] >= cfg.side_threshold
            still = h.velocity == (0.0, 0.0) and h.speed_sigma == 0.0
            if side and not h.contact and near_origin and still and self._stayed(b, obs, si[i]):
                side = False  # it stood there when the object was still seen: not hiding it
            coverers.append((h, ci[i] if contact else -1))
            if not h.contact:
                j = ci[i] if contact else (si[i] if side else -1)
                h.relation = _BEHIND if j >= 0 else _AT
                h.ref = obs.symbols[j] if j >= 0 else ""
            if contact or (h.contact and h.ref not in obs.index):
                pass  # covered from above, or its container is hidden too
            elif side:
                # an object passing by hides a spot only for a moment: half the loss
                vx, vy = obs.velocity(obs.symbols[si[i]], t)
                if math.hypot(vx, vy) > cfg.min_speed:
                    h.weight *= 1.0 - p_view * (1.0 - math.sqrt(gone))
            else:
                h.weight *= 1.0 - p_view * (1.0 - gone)  # it would have been seen there
            kept += h.weight
        if kept <= 0.0:  # every explanation went away with a lost carrier
            b.confidence = 0.0
            lost = lost_belief(b, t, LostReason.UNCERTAIN)
            return TrackEstimate(b.symbol, AnchorState.LOST, b.origin, lost)
        b.confidence *= kept * math.exp(-dt / cfg.forget_tau_s)
        for h in b.hypotheses:
            h.weight /= kept
        if dt > 0:
            self._mix(b, t, obs)
        self._capture(b, t, obs, coverers)
        if self._acquired:
            self._succeed(b, t)
        self._prune(b)
        b.updated = t
        successor = self._replaced_by(b)
        if successor:
            lost = lost_belief(b, t, LostReason.REPLACED, successor)
            return TrackEstimate(b.symbol, AnchorState.LOST, b.origin, lost)
        if b.confidence < cfg.lost_confidence:
            reason = LostReason.GONE if kept < 0.999 else LostReason.FORGOTTEN
            return TrackEstimate(b.symbol, AnchorState.LOST, b.origin, lost_belief(b, t, reason))
        top = b.top
        if top.sigma > cfg.lost_sigma:
            lost = lost_belief(b, t, LostReason.UNCERTAIN)
            return TrackEstimate(b.symbol, AnchorState.LOST, b.origin, lost)
        if not self._changed(b):
            return None
        return TrackEstimate(b.symbol, AnchorState.TRACKED, top.mean, stored_belief(b))

    @staticmethod
    def _stayed(b: Belief, obs: ObservedSet, j: int) -> bool:
        """Whether observed anchor ``j`` was a neighbour of ``b`` and has not moved since."""
        symbol = obs.symbols[j]
        for s, _, x, y in b.neighbours:
            if s == symbol:
                return math.hypot(obs.pos[j, 0] - x, obs.pos[j, 1] - y) < 0.03
        return False

    @staticmethod
    def _covisible(b: Belief, obs: ObservedSet) -> float | None:
        """The weighted share of ``b``'s still neighbours perceived now (``None``: it had
        none). A neighbour once seen 5 cm or more from where it stood, or believed to carry
        or cover it, is a mover from then on: when it vanishes, it has gone, not the camera."""
        if not b.neighbours:
            return None
        b.movers.update(h.ref for h in b.hypotheses if h.contact)
        index, pos = obs.index, obs.pos
        seen = still = 0.0
        for symbol, w, x, y in b.neighbours:
            j = index.get(symbol)
            if j is not None and math.hypot(pos[j, 0] - x, pos[j, 1] - y) >= _MOVED:
                b.movers.add(symbol)
            if symbol in b.movers:
                continue
            still += w
            if j is not None:
                seen += w
        return seen / still if still > 0.0 else None

    def _capture(
        self, b: Belief, t: float, obs: ObservedSet, coverers: list[tuple[Hypothesis, int]]
    ) -> None:
        """Free hypotheses hand weight to objects that come to cover them from above."""
        cfg = self.config
        refs = {h.ref for h in b.hypotheses if h.contact}
        share = 1.0 - cfg.free_prior if b.since == t else cfg.capture_share
        born: list[Hypothesis] = []
        for h, j in coverers:
            if h.contact or j < 0 or share <= 0:
                continue
            symbol = obs.symbols[j]
            coverer = obs.anchors[symbol]
            if symbol in refs or coverer.category == b.category or _alike(b, coverer):
                continue  # not inside itself, nor inside its own look-alike
            moving = h.velocity != (0.0, 0.0) or h.speed_sigma > 0.0
            if moving and math.hypot(*obs.velocity(symbol, t)) < cfg.min_speed:
                continue  # a moving thing passing behind a still one is not caught by it
            rx, ry, rz = (float(v) for v in obs.pos[j])
            relation = Relation.UNDER if rz > h.mean[2] else Relation.IN
            w = h.weight * share
            h.weight -= w
            base = (h.mean[0] - rx, h.mean[1] - ry, h.mean[2])
            new = Hypothesis(relation, symbol, w, base, t, h.sigma, ref_start=(rx, ry))
            new.mean, new.sigma = h.mean, h.sigma
            born.append(new)
            refs.add(symbol)
        b.hypotheses.extend(born)

    def _succeed(self, b: Belief, t: float) -> None:
        """Contact hypotheses whose hidden reference reappeared under a new symbol follow it."""
        cfg = self.config
        born: list[Hypothesis] = []
        refs = {h.ref for h in b.hypotheses if h.contact}
        for h in list(b.hypotheses):
            if not h.contact or h.ref not in self._current:
                continue
            ref = self._current[h.ref]
            rx, ry = h.mean[0] - h.base[0], h.mean[1] - h.base[1]
            for new in self._acquired:
                if new.symbol in refs or not look_alike(ref, new):
                    continue
                d = math.hypot(new.position[0] - rx, new.position[1] - ry)
                gate = cfg.succession_gate + h.sigma
                if d > 2 * gate:
                    continue
                w = h.weight * math.exp(-0.5 * (d / gate) ** 2)
                h.weight -= w
                nx, ny = new.position[0], new.position[1]
                heir = Hypothesis(h.relation, new.symbol, w, h.base, t, h.sigma, ref_start=(nx, ny))
                heir.mean = (nx + h.base[0], ny + h.base[1], h.base[2])
                heir.sigma, heir.carried = h.sigma, h.carried
                born.append(heir)
                refs.add(new.symbol)
        b.hypotheses.extend(born)

    def _replaced_by(self, b: Belief) -> str:
        """A new look-alike anchor where ``b`` is believed to be (anchoring made a new
        anchor for it): its symbol, else ""."""
        top = b.top
        gate = max(self.config.replace_gate, top.sigma)
        for new in self._acquired:
            if _alike(b, new) and math.dist(new.position, top.mean) <= gate:
                return new.symbol
        return ""

    def _swap_probability(self, a: str, b: str, obs: ObservedSet) -> float:
        """Chance that anchoring swapped look-alikes ``a`` and ``b`` in this frame: their
        constant-velocity predictions against the observed positions, kept vs swapped."""
        key = (a, b) if a < b else (b, a)
        cached = self._swap_cache.get(key)
        if cached is not None:
            return cached
        p = 0.0
        pa, pb = _previous(obs.anchors[a]), _previous(obs.anchors[b])
        if pa is not None and pb is not None:
            na, nb = obs.anchors[a].position, obs.anchors[b].position
            (xa, ya, sa), (xb, yb, sb) = pa, pb
            keep = (na[0] - xa) ** 2 + (na[1] - ya) ** 2 + (nb[0] - xb) ** 2 + (nb[1] - yb) ** 2
            swap = (na[0] - xb) ** 2 + (na[1] - yb) ** 2 + (nb[0] - xa) ** 2 + (nb[1] - ya) ** 2
            s2 = (0.02 + 0.5 * max(sa, sb)) ** 2
            z = (swap - keep) / (2.0 * s2)
            p = 0.0 if z > 50 else 1.0 / (1.0 + math.exp(z))
        self._swap_cache[key] = p
        return p

    def _swaps_of(self, symbol: str, obs: ObservedSet) -> list[tuple[str, float]]:
        """Look-alikes of observed ``symbol`` close to it, with the chance that anchoring
        swapped them in this frame (once per frame and reference)."""
        found = self._swaps.get(symbol)
        if found is not None:
            return found
        cfg = self.config
        i = obs.index[symbol]
        d = np.hypot(obs.pos[:, 0] - obs.pos[i, 0], obs.pos[:, 1] - obs.pos[i, 1])
        ref = obs.anchors[symbol]
        found = []
        for j in np.flatnonzero(d <= cfg.mix_radius):
            other = obs.symbols[int(j)]
            if other == symbol or not look_alike(ref, obs.anchors[other]):
                continue
            p = self._swap_probability(symbol, other, obs)
            if p >= cfg.mix_min:
                found.append((other, p))
        self._swaps[symbol] = found
        return found

    def _mix(self, b: Belief, t: float, obs: ObservedSet) -> None:
        """Identity mixing between look-alike references seen close together."""
        transfers: list[tuple[Hypothesis, str, float]] = []
        for h in b.hypotheses:
            if h.contact and h.ref in obs.index:
                for other, p in self._swaps_of(h.ref, obs):
                    transfers.append((h, other, p * h.weight))
        if not transfers:
            return
        by_ref = {h.ref: h for h in b.hypotheses if h.contact}
        for h, _, w in transfers:
            h.weight -= w
        for h, other, w in transfers:
            target = by_ref.get(other)
            if target is None:
                i = obs.index[other]
                rx, ry = float(obs.pos[i, 0]), float(obs.pos[i, 1])
                # same place relative to the other reference as to the first
                base = (h.base[0], h.base[1], h.base[2])
                target = Hypothesis(h.relation, other, 0.0, base, t, h.sigma, ref_start=(rx, ry))
                target.mean = (rx + base[0], ry + base[1], base[2])
                target.sigma = h.sigma
                target.carried = h.carried
                b.hypotheses.append(target)
                by_ref[other] = target
            target.weight += w

    def _prune(self, b: Belief) -> None:
        cfg = self.config
        if len(b.hypotheses) == 1:
            b.hypotheses[0].weight = 1.0
            return
        merged: dict[tuple[bool, str], Hypothesis] = {}
        out: list[Hypothesis] = []
        for h in sorted(b.hypotheses, key=lambda h: -h.weight):
            key = (h.contact, h.ref if h.contact else "")
            same = merged.get(key)
            if same is not None:
                same.weight += h.weight
                continue
            merged[key] = h
            out.append(h)
        keep = [h for h in out if h.weight >= cfg.prune][: cfg.max_hypotheses] or out[:1]
        total = sum(h.weight for h in keep)
        for h in keep:
            h.weight = h.weight / total if total > 0 else 1.0 / len(keep)
        b.hypotheses = sorted(keep, key=lambda h: -h.weight)

    def _changed(self, b: Belief) -> bool:
        cfg = self.config
        top = b.top
        weights = {(h.relation.value, h.ref): h.weight for h in b.hypotheses}
        state = (top.mean, weights, b.confidence)
        old = b.emitted
        b.emitted = state
        if old is None:
            return True
        mean, previous, confidence = old
        if math.dist(mean, top.mean) > cfg.emit_position:
            return True
        if abs(confidence - b.confidence) > cfg.emit_confidence:
            return True
        keys = set(weights) | set(previous)
        if any(abs(weights.get(k, 0.0) - previous.get(k, 0.0)) > cfg.emit_weight for k in keys):
            return True
        b.emitted = old  # compare with what was sent, not with the last frame
        return False


def _alike(b: Belief, anchor: Anchor) -> bool:
    return same_look(b.color, b.extent, anchor.color, anchor.extent)


def _position_at(anchor: Anchor, t: float) -> Vec3:
    """Where ``anchor`` was at ``t`` (its latest history entry not after ``t``)."""
    for o in reversed(anchor.history):
        if o.t <= t + 1e-6:
            return o.position
    return anchor.position


def _last_observed(anchor: Anchor) -> tuple[float, float, float]:
    for o in reversed(anchor.history):
        if o.state is AnchorState.OBSERVED:
            return o.position
    return anchor.position


def _previous(anchor: Anchor) -> tuple[float, float, float] | None:
    """The constant-velocity prediction, for now, from the observations before the latest:
    ``(x, y, travel)`` with ``travel`` the distance moved in one step (for the spread).

    ``None`` unless the anchor was also perceived in the frame before (an anchor seen again
    after being hidden was re-acquired against its tracked position: no second guess)."""
    recent = anchor.history[-6:]
    if len(recent) < 2 or recent[-2].state is not AnchorState.OBSERVED:
        return None
    seen = [o for o in recent if o.state is AnchorState.OBSERVED]
    now, prev = seen[-1], seen[-2]
    if now.t - prev.t > 0.5:
        return None
    if len(seen) >= 3 and prev.t - seen[-3].t > 1e-6:
        before = seen[-3]
        k = (now.t - prev.t) / (prev.t - before.t)
        vx = (prev.position[0] - before.position[0]) * k
        vy = (prev.position[1] - before.position[1]) * k
    else:
        vx = vy = 0.0
    return (prev.position[0] + vx, prev.position[1] + vy, math.hypot(vx, vy))

"""What anchoring remembers per anchor beyond the model fields, and the acquire / re-acquire rules.

Static attributes are *accumulated* over re-acquisitions (as in the seed's implementation,
which sums histograms and class predictions): the colour histogram and f-sum are running
means, the class hypotheses a running mean of the CNN's top-k probabilities, the colour and
size symbols decayed votes. The running means count at most ``memory`` observations, so
they follow slow changes (lighting) instead of freezing. The category shown on the anchor
is the leader of the class means; the symbol keeps the class it was acquired with.

The accumulated state is the anchor's typed field ``matching``
(:class:`~anchoring.anchor_state.MatchState`), stored as the ``matching`` sub-document of the
anchor's document (:mod:`anchoring.store.codec`). Its values are kept at the precision the
store keeps (6 decimals), so an anchor read back from the database is the one in memory.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Final

import numpy as np

from anchoring.anchor_state import UNKNOWN_CATEGORY, MatchState
from anchoring.model import Anchor, AnchorState, FloatArray, Observation
from anchoring.perception.percept import PerceptAttributes

__all__ = [
    "MAX_CLASSES",
    "UNKNOWN_CATEGORY",
    "UNKNOWN_SYNSET",
    "VOTE_DECAY",
    "MatchState",
    "acquire",
    "anchor_classes",
    "percept_hypotheses",
    "reacquire",
]

UNKNOWN_SYNSET: Final = "object.n.01"
MAX_CLASSES: Final = 8
VOTE_DECAY: Final = 0.9
_DIGITS: Final = 6


def _stored(state: MatchState) -> MatchState:
    """``state`` at the precision it is stored with (the running means go on from there)."""
    return MatchState(
        state.n,
        {c: round(p, _DIGITS) for c, p in state.classes.items()},
        {c: state.synsets.get(c, "") for c in state.classes},
        {k: round(w, _DIGITS) for k, w in state.colors.items()},
        {k: round(w, _DIGITS) for k, w in state.sizes.items()},
    )


def anchor_classes(anchor: Anchor) -> Mapping[str, float]:
    """The class distribution of an anchor: ``MatchState.of(anchor).classes``, without
    making the fallback state (frame matching needs it for every candidate row it makes)."""
    matching = anchor.matching
    if matching is not None:
        return matching.classes
    return {anchor.category: max(anchor.class_probability, 1e-3)}


def percept_hypotheses(p: PerceptAttributes) -> tuple[dict[str, float], dict[str, str]]:
    """Class symbol → probability and → synset of a percept's hypotheses."""
    probs: dict[str, float] = {}
    synsets: dict[str, str] = {}
    for c in p.top_k or ():
        if c.category and c.probability > 0.0:
            probs[c.category] = max(probs.get(c.category, 0.0), float(c.probability))
            synsets.setdefault(c.category, c.synset)
    if not probs and p.category and p.probability > 0.0:
        probs[p.category] = float(p.probability)
        synsets[p.category] = p.synset
    return probs, synsets


def _vote(votes: Mapping[str, float], name: str) -> dict[str, float]:
    out = {k: w * VOTE_DECAY for k, w in votes.items() if w * VOTE_DECAY > 1e-3}
    out[name] = out.get(name, 0.0) + 1.0
    return out


def _leader(votes: Mapping[str, float], default: str) -> str:
    return max(votes, key=votes.__getitem__) if votes else default


def _mean(old: FloatArray | None, new: FloatArray, w_old: float) -> FloatArray:
    if old is None:
        return new.copy()
    # (w old + new) / (w + 1) in float64, without temporaries
    out = np.multiply(old, w_old, dtype=np.float64)
    np.add(out, new, out=out, dtype=np.float64)
    out /= w_old + 1.0
    return out.astype(np.float32)


def acquire(
    symbol: str,
    percept: PerceptAttributes,
    t: float,
    *,
    color: str,
    size: str,
    history_limit: int,
) -> Anchor:
    """A new anchor ``symbol`` for ``percept`` perceived at ``t`` (§4.4: acquire).

    ``color`` and ``size`` are the percept's grounded predicates.
    """
    probs, synsets = percept_hypotheses(percept)
    state = MatchState(1, probs, synsets, {color: 1.0}, {size: 1.0})
    category, probability = state.top_class
    obs = Observation(t, percept.position, AnchorState.OBSERVED, percept.extent, percept.location)
    return Anchor(
        symbol=symbol,
        category=category,
        synset=synsets.get(category, UNKNOWN_SYNSET),
        color=color,
        size=size,
        created=t,
        last_seen=t,
        position=percept.position,
        extent=percept.extent,
        location=percept.location,
        state=AnchorState.OBSERVED,
        class_probability=min(max(probability, 0.0), 1.0),
        color_histogram=percept.color_histogram.copy(),
        fsum=percept.fsum.copy(),
        history=(obs,) if history_limit > 0 else (),
        matching=_stored(state),
    )


def reacquire(
    anchor: Anchor,
    percept: PerceptAttributes,
    t: float,
    *,
    color: str,
    size: str,
    history_limit: int,
    memory: int = 20,
) -> Anchor:
    """``anchor`` re-acquired by ``percept`` at ``t`` (§4.4: re-acquire).

    Volatile attributes (position, extent, location, state) become the percept's and are
    appended to the history with the time; static ones are accumulated (module docs).
    """
    old = MatchState.of(anchor)
    w = float(min(old.n, memory))
    probs, synsets = percept_hypotheses(percept)
    classes = {c: (w * p + probs.get(c, 0.0)) / (w + 1.0) for c, p in old.classes.items()}
    for c, p in probs.items():
        if c not in classes:
            classes[c] = p / (w + 1.0)
    keep = sorted(classes, key=classes.__getitem__, reverse=True)[:MAX_CLASSES]
    state = MatchState(
        n=min(old.n + 1, memory),
        classes={c: classes[c] for c in keep},
        synsets={c: synsets.get(c) or old.synsets.get(c, "") for c in keep},
        colors=_vote(old.colors, color),
        sizes=_vote(old.sizes, size),
    )
    category, probability = state.top_class
    obs = Observation(t, percept.position, AnchorState.OBSERVED, percept.extent, percept.location)
    # the static attributes in the same copy (an anchor is validated per copy)
    return anchor.observe(
        obs,
        history_limit=history_limit,
        category=category,
        synset=state.synsets.get(category) or anchor.synset,
        color=_leader(state.colors, color),
        size=_leader(state.sizes, size),
        class_probability=min(max(probability, 0.0), 1.0),
        color_histogram=_mean(anchor.color_histogram, percept.color_histogram, w),
        fsum=_mean(anchor.fsum, percept.fsum, w),
        matching=_stored(state),
    )

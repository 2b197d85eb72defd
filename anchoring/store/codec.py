"""Anchor ↔ MongoDB document codec.

Document layout of the ``anchors`` collection (one document per symbol, ``_id`` = symbol)::

    {_id: "mug-2", symbol: "mug-2",
     description: {class: "mug", color: "red", size: "small"},   # compound index
     synset: "mug.n.04", class_probability: 0.93,
     created: Date, last_seen: Date, updated: Date, rev: 7,
     state: "observed", position: [x, y, z], extent: [dx, dy, dz],
     location: "shelf", room: "kitchen",
     color_histogram: BinData(float32 LE, 16x4x4), fsum: BinData(float32 LE, 32x8),
     merged: ["mug-5"], hypernyms: ["entity.n.01", ...],            # multikey index
     history: [{t: Date, p: [x, y, z], s: "observed", e: [..], l: "shelf"}, ...],
     matching: {n: 12, classes: [{c: "mug", s: "mug.n.04", p: 0.71}, ...],   # or null
                colors: [{k: "red", w: 3.4}, ...], sizes: [{k: "small", w: 3.1}, ...]},
     tracking: {v: 1, since: 1700000002.4, updated: 1700000009.8, confidence: 0.97,  # or null
                hypotheses: [{relation: "under", of: "cup-2", p: 0.71, sigma: 0.021,
                              carried: true, position: {x: 0.1, y: 0.05, z: 0.78}}, ...],
                lost: 1700000011.0, reason: "gone", successor: "apple-2"},  # once lost
     extra: {...}}

The same document is the ``doc`` of a journal ``put`` entry (:mod:`anchoring.store.journal`).

``matching`` and ``tracking`` hold :class:`~anchoring.anchor_state.MatchState` and
:class:`~anchoring.anchor_state.TrackingBelief` as lists of small objects: FerretDB refuses
arrays directly inside arrays, and field names cannot carry the dots of class symbols.
Documents written before they were typed fields keep them in ``extra.matching`` and
``extra.tracking`` (same layout); they are read from there when the top-level fields are
absent (and dropped from ``extra``). A sub-document that cannot be read decodes to ``None``
(the anchor's state is then made from its model fields; a lost belief is not restored).

Arrays are stored as BSON binary (little-endian float32) because FerretDB decodes numeric
arrays element by element: a scan of documents with 256-element arrays is ~10x slower.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from datetime import UTC, datetime
from typing import Any, Final

import numpy as np
from bson.binary import Binary

from anchoring.anchor_state import (
    LostReason,
    MatchState,
    Relation,
    TrackingBelief,
    TrackingHypothesis,
)
from anchoring.errors import InvalidAnchorError
from anchoring.model import (
    COLOR_HIST_BINS,
    FSUM_SHAPE,
    Anchor,
    AnchorState,
    FloatArray,
    Observation,
    Vec3,
)

log = logging.getLogger(__name__)

_LE_F32: Final = np.dtype("<f4")
MATCHING: Final = "matching"
TRACKING: Final = "tracking"
TRACKING_VERSION: Final = 1


def to_datetime(t: float) -> datetime:
    """Seconds since the epoch → timezone-aware UTC datetime (BSON Date)."""
    return datetime.fromtimestamp(t, tz=UTC)


def from_datetime(value: datetime | float | int) -> float:
    """BSON Date (naive UTC from pymongo by default, or aware) → seconds since the epoch."""
    if isinstance(value, datetime):
        if value.tzinfo is None:
            value = value.replace(tzinfo=UTC)
        return value.timestamp()
    return float(value)


def _encode_array(value: FloatArray | None) -> Binary | None:
    if value is None:
        return None
    return Binary(np.ascontiguousarray(value, dtype=_LE_F32).tobytes())


def _decode_array(raw: bytes | None, shape: tuple[int, ...]) -> FloatArray | None:
    if raw is None:
        return None
    # A read-only view on the BSON bytes: anchors are immutable, so no copy is needed.
    array = np.frombuffer(raw, dtype=_LE_F32)
    if array.size != math.prod(shape):
        raise InvalidAnchorError(f"stored array has {array.size} values, expected shape {shape}")
    return array.reshape(shape).astype(np.float32, copy=False)


def _vec3(value: Any) -> Vec3:
    x, y, z = (float(v) for v in value)
    return (x, y, z)


def encode_observation(obs: Observation) -> dict[str, Any]:
    doc: dict[str, Any] = {"t": to_datetime(obs.t), "p": list(obs.position), "s": obs.state.value}
    if obs.extent is not None:
        doc["e"] = list(obs.extent)
    if obs.location:
        doc["l"] = obs.location
    return doc


def decode_observation(doc: Mapping[str, Any]) -> Observation:
    extent = doc.get("e")
    return Observation(
        t=from_datetime(doc["t"]),
        position=_vec3(doc["p"]),
        state=AnchorState(doc.get("s", AnchorState.OBSERVED)),
        extent=_vec3(extent) if extent is not None else None,
        location=str(doc.get("l", "")),
    )


def encode_matching(state: MatchState) -> dict[str, Any]:
    """The ``matching`` sub-document of ``state`` (module docs)."""
    return {
        "n": int(state.n),
        "classes": [
            {"c": c, "s": state.synsets.get(c, ""), "p": float(p)} for c, p in state.classes.items()
        ],
        "colors": [{"k": k, "w": float(w)} for k, w in state.colors.items()],
        "sizes": [{"k": k, "w": float(w)} for k, w in state.sizes.items()],
    }


def decode_matching(raw: Any) -> MatchState | None:
    """The :class:`MatchState` of a ``matching`` sub-document; ``None`` when damaged."""
    if not isinstance(raw, Mapping):
        return None
    try:
        entries = raw.get("classes", ())
        return MatchState(
            n=int(raw.get("n", 1)),
            classes={str(e["c"]): float(e["p"]) for e in entries},
            synsets={str(e["c"]): str(e.get("s", "")) for e in entries},
            colors={str(e["k"]): float(e["w"]) for e in raw.get("colors", ())},
            sizes={str(e["k"]): float(e["w"]) for e in raw.get("sizes", ())},
        )
    except (AttributeError, KeyError, TypeError, ValueError):
        return None


def _point(v: Vec3) -> dict[str, float]:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def encode_tracking(belief: TrackingBelief) -> dict[str, Any]:
    """The ``tracking`` sub-document of ``belief`` (module docs)."""
    doc: dict[str, Any] = {
        "v": TRACKING_VERSION,
        "since": float(belief.since),
        "updated": float(belief.updated),
        "confidence": float(belief.confidence),
        "hypotheses": [
            {
                "relation": h.relation.value,
                "of": h.of,
                "p": float(h.p),
                "sigma": float(h.sigma),
                "carried": bool(h.carried),
                "position": _point(h.position),
            }
            for h in belief.hypotheses
        ],
    }
    if belief.lost is not None:
        doc["lost"] = float(belief.lost)
        doc["reason"] = belief.reason.value if belief.reason is not None else ""
        if belief.successor:
            doc["successor"] = belief.successor
    return doc


def decode_tracking(raw: Any) -> TrackingBelief | None:
    """The :class:`TrackingBelief` of a ``tracking`` sub-document; ``None`` when damaged or
    of another format version."""
    if not isinstance(raw, Mapping) or raw.get("v") != TRACKING_VERSION:
        return None
    try:
        hypotheses = tuple(
            TrackingHypothesis(
                relation=Relation(h["relation"]),
                of=str(h.get("of", "")),
                p=float(h["p"]),
                sigma=float(h.get("sigma", 0.05)),
                carried=bool(h.get("carried", False)),
                position=_vec3(h["position"][k] for k in "xyz"),
            )
            for h in raw.get("hypotheses", ())
        )
        lost = raw.get("lost")
        reason = raw.get("reason") or None
        return TrackingBelief(
            since=float(raw["since"]),
            updated=float(raw["updated"]),
            confidence=float(raw.get("confidence", 1.0)),
            hypotheses=hypotheses,
            lost=float(lost) if lost is not None else None,
            reason=LostReason(reason) if lost is not None and reason is not None else None,
            successor=str(raw.get("successor", "")) if lost is not None else "",
        )
    except (AttributeError, KeyError, TypeError, ValueError):
        return None


def _decode_state(
    doc: Mapping[str, Any],
) -> tuple[MatchState | None, TrackingBelief | None, dict[str, Any]]:
    """The matching state, tracking belief and user ``extra`` of a document, reading the
    legacy location (``extra.matching``, ``extra.tracking``) when the fields are absent."""
    extra = dict(doc.get("extra") or {})
    fields: dict[str, Any] = {}
    for key in (MATCHING, TRACKING):
        if key in doc:
            fields[key] = doc[key]
        elif key in extra:  # written before the state became typed fields
            fields[key] = extra.pop(key)
    raw_matching, raw_tracking = fields.get(MATCHING), fields.get(TRACKING)
    matching = decode_matching(raw_matching) if raw_matching is not None else None
    tracking = decode_tracking(raw_tracking) if raw_tracking is not None else None
    for key, raw, value in ((MATCHING, raw_matching, matching), (TRACKING, raw_tracking, tracking)):
        if raw is not None and value is None:
            log.warning("anchor %r: unreadable %s state ignored", doc.get("_id"), key)
    return matching, tracking, extra


def encode_anchor(anchor: Anchor, *, rev: int, updated: float) -> dict[str, Any]:
    """Return the MongoDB document of ``anchor``."""
    return {
        "_id": anchor.symbol,
        "symbol": anchor.symbol,
        "description": {"class": anchor.category, "color": anchor.color, "size": anchor.size},
        "synset": anchor.synset,
        "class_probability": float(anchor.class_probability),
        "created": to_datetime(anchor.created),
        "last_seen": to_datetime(anchor.last_seen),
        "updated": to_datetime(updated),
        "rev": rev,
        "state": anchor.state.value,
        "position": list(anchor.position),
        "extent": list(anchor.extent),
        "location": anchor.location,
        "room": anchor.room,
        "color_histogram": _encode_array(anchor.color_histogram),
        "fsum": _encode_array(anchor.fsum),
        "merged": list(anchor.merged),
        "hypernyms": list(anchor.hypernyms),
        "history": [encode_observation(o) for o in anchor.history],
        # always present (null when unset): a document without them is a legacy one
        MATCHING: encode_matching(anchor.matching) if anchor.matching is not None else None,
        TRACKING: encode_tracking(anchor.tracking) if anchor.tracking is not None else None,
        "extra": dict(anchor.extra),
    }


def decode_anchor(doc: Mapping[str, Any]) -> Anchor:
    """Return the anchor stored in ``doc``.

    Raises:
        InvalidAnchorError: the document is not a valid anchor document.
    """
    try:
        description = doc["description"]
        matching, tracking, extra = _decode_state(doc)
        return Anchor(
            symbol=str(doc["_id"]),
            category=str(description["class"]),
            synset=str(doc.get("synset", "")),
            color=str(description.get("color", "")),
            size=str(description.get("size", "")),
            created=from_datetime(doc["created"]),
            last_seen=from_datetime(doc["last_seen"]),
            position=_vec3(doc["position"]),
            extent=_vec3(doc.get("extent", (0.0, 0.0, 0.0))),
            location=str(doc.get("location", "")),
            room=str(doc.get("room", "")),
            state=AnchorState(doc.get("state", AnchorState.OBSERVED)),
            class_probability=float(doc.get("class_probability", 1.0)),
            color_histogram=_decode_array(doc.get("color_histogram"), COLOR_HIST_BINS),
            fsum=_decode_array(doc.get("fsum"), FSUM_SHAPE),
            merged=tuple(str(s) for s in doc.get("merged", ())),
            hypernyms=tuple(str(s) for s in doc.get("hypernyms", ())),
            history=tuple(decode_observation(o) for o in doc.get("history", ())),
            matching=matching,
            tracking=tracking,
            extra=extra,
            rev=int(doc.get("rev", 0)),
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise InvalidAnchorError(f"invalid anchor document {doc.get('_id')!r}: {exc}") from exc

"""JSON forms of anchors and anchor changes, as services, topics and REST return them.

Positions and extents are ROS ``geometry_msgs/Point``-like objects ``{x, y, z}`` (metres);
times are seconds since the epoch (floats), like a ROS ``time`` flattened.
"""

from __future__ import annotations

from typing import Any

import orjson

from anchoring.model import Anchor, Observation, Vec3
from anchoring.store import AnchorChange
from anchoring.tracking.belief import tracking_summary

ANCHOR_CHANGE_TYPE = "anchoring_msgs/AnchorChange"


def point(v: Vec3) -> dict[str, float]:
    return {"x": v[0], "y": v[1], "z": v[2]}


def anchor_summary(anchor: Anchor) -> dict[str, Any]:
    """The anchor as ``/anchoring/find`` lists it."""
    return {
        "symbol": anchor.symbol,
        "class": anchor.category,
        "synset": anchor.synset,
        "color": anchor.color,
        "size": anchor.size,
        "location": anchor.location,
        "room": anchor.room,
        "state": anchor.state.value,
        "position": point(anchor.position),
        "last_seen": anchor.last_seen,
        "created": anchor.created,
        "probability": anchor.class_probability,
        "tracking": tracking_summary(anchor),
    }


def observation_json(obs: Observation) -> dict[str, Any]:
    return {
        "t": obs.t,
        "position": point(obs.position),
        "state": obs.state.value,
        "extent": point(obs.extent) if obs.extent is not None else None,
        "location": obs.location,
    }


def anchor_detail(
    anchor: Anchor, *, history_limit: int | None = None, attributes: bool = False
) -> dict[str, Any]:
    """The anchor with its history, as ``/anchoring/get`` and ``GET /anchors/{symbol}`` give it.

    ``attributes`` adds the colour histogram and f-sum as flat lists (256 floats each).
    """
    history = anchor.history if history_limit is None else anchor.history[-history_limit:]
    doc = anchor_summary(anchor)
    doc.update(
        extent=point(anchor.extent),
        merged=list(anchor.merged),
        hypernyms=list(anchor.hypernyms),
        history=[observation_json(o) for o in history],
        extra=dict(anchor.extra),
    )
    if attributes:
        doc["color_histogram"] = (
            anchor.color_histogram.ravel().tolist() if anchor.color_histogram is not None else None
        )
        doc["fsum"] = anchor.fsum.ravel().tolist() if anchor.fsum is not None else None
    return doc


class SummaryCache:
    """Summaries of unchanged anchors are built once: the working set's anchors are
    immutable, so a cached summary is valid while the index holds the same object.

    Args:
        max_encoded: how many encoded summaries (:meth:`encoded`) are kept; past that the
            cache starts again empty (a million anchors' would take half a gigabyte).
    """

    def __init__(self, max_encoded: int = 1 << 18) -> None:
        self._cache: dict[str, tuple[Anchor, dict[str, Any]]] = {}
        self._encoded: dict[str, tuple[Anchor, orjson.Fragment]] = {}
        self._max_encoded = max_encoded

    def get(self, anchor: Anchor) -> dict[str, Any]:
        hit = self._cache.get(anchor.symbol)
        if hit is not None and hit[0] is anchor:
            return hit[1]
        summary = anchor_summary(anchor)
        self._cache[anchor.symbol] = (anchor, summary)
        return summary

    def encoded(self, anchor: Anchor) -> orjson.Fragment:
        """The summary as JSON text, to be embedded as it is in a reply that orjson encodes
        (``/anchoring/find``): one contiguous copy per anchor instead of a walk over a dict
        of fifteen objects scattered in memory, which is what a large anchor space costs.
        """
        hit = self._encoded.get(anchor.symbol)
        if hit is not None and hit[0] is anchor:
            return hit[1]
        cached = self._cache.get(anchor.symbol)
        fresh = cached is not None and cached[0] is anchor
        summary = cached[1] if cached is not None and fresh else anchor_summary(anchor)
        fragment = orjson.Fragment(orjson.dumps(summary, option=orjson.OPT_SERIALIZE_NUMPY))
        if len(self._encoded) >= self._max_encoded:
            self._encoded.clear()
        self._encoded[anchor.symbol] = (anchor, fragment)
        return fragment

    def forget(self, symbol: str) -> None:
        self._cache.pop(symbol, None)
        self._encoded.pop(symbol, None)


def change_message(change: AnchorChange, cache: SummaryCache | None = None) -> dict[str, Any]:
    """The ``/anchoring/anchors`` message of one change."""
    anchor = None
    if change.anchor is not None:
        anchor = cache.get(change.anchor) if cache else anchor_summary(change.anchor)
    return {
        "kind": change.kind.value,
        "symbol": change.symbol,
        "stamp": change.t,
        "anchor": anchor,
        "merged_into": change.merged_into,
    }

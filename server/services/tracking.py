"""``/anchoring/where``: where an anchor is, or is believed to be (issue 7).

The tracker (:class:`~anchoring.tracking.AnchorTracker`) runs inside percept anchoring (it is
the manager's *track* hook) and stores its beliefs in ``anchor.tracking``; this
service only reads the store's in-memory index, so it answers from any server process
sharing the anchor space, and after a restart::

    call_service /anchoring/where {"symbol": "tennis_ball-1"}
    → {"symbol": "tennis_ball-1", "class": "tennis_ball", "state": "tracked",
       "position": {x, y, z}, "last_seen": 1700000002.3, "since": 1700000002.4,
       "confidence": 0.97, "reason": "", "successor": "",
       "hypotheses": [{"relation": "under", "of": "cup-2", "p": 0.71, "sigma": 0.02,
                       "carried": true, "position": {x, y, z},
                       "of_class": "cup", "of_color": "blue", "of_state": "observed"},
                      ...]}

An observed anchor has one hypothesis, ``{"relation": "seen", "p": 1.0, ...}``; a lost one
none (``reason`` says why, ``position`` is where it was last seen, ``successor`` names the
new anchor that appeared where it was believed to be, if any).

Wiring: :func:`tracking_plugin` (a default server plugin, after ``perception_plugin``)
makes the tracker, hands it to the perception service's manager and registers the
services. Anchor records carry the compact form,
:func:`~anchoring.tracking.belief.tracking_summary` (``server/wire.py``).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any, Final

from anchoring.errors import AnchorNotFoundError
from anchoring.model import Anchor, AnchorState
from anchoring.store import AnchorIndex, AnchorStore
from anchoring.tracking import AnchorTracker, TrackerConfig
from server.args import check_keys, req_str
from server.rosbridge.hub import Hub
from server.runtime import Runtime
from server.wire import point

log = logging.getLogger(__name__)

WHERE_SERVICE: Final = "/anchoring/where"
WHERE_TYPE: Final = "anchoring_msgs/Where"
STATUS_SERVICE: Final = "/anchoring/tracking/status"
STATUS_TYPE: Final = "anchoring_msgs/TrackingStatus"
__all__ = ["TrackingService", "tracking_plugin", "where_reply"]


def where_reply(anchor: Anchor, index: AnchorIndex) -> dict[str, Any]:
    """The ``/anchoring/where`` answer for ``anchor`` (module docs)."""
    reply: dict[str, Any] = {
        "symbol": anchor.symbol,
        "class": anchor.category,
        "color": anchor.color,
        "state": anchor.state.value,
        "position": point(anchor.position),
        "last_seen": anchor.last_seen,
        "since": anchor.last_seen,
        "confidence": 1.0,
        "reason": "",
        "successor": "",
        "hypotheses": [],
    }
    stored = anchor.tracking
    if anchor.state is AnchorState.OBSERVED or stored is None:
        if anchor.state is AnchorState.OBSERVED:
            reply["hypotheses"] = [
                {
                    "relation": "seen",
                    "of": "",
                    "p": 1.0,
                    "sigma": 0.0,
                    "carried": False,
                    "position": point(anchor.position),
                }
            ]
        elif anchor.state is AnchorState.LOST:
            reply["confidence"] = 0.0
        return reply
    reply["since"] = stored.since
    reply["confidence"] = stored.confidence
    if stored.is_lost:
        reply["reason"] = stored.reason.value if stored.reason is not None else ""
        reply["successor"] = stored.successor
        return reply
    hypotheses = []
    for h in stored.hypotheses:
        other = index.get(h.of) if h.of else None
        hypotheses.append(
            {
                "relation": h.relation.value,
                "of": h.of,
                "p": h.p,
                "sigma": h.sigma,
                "carried": h.carried,
                "position": point(h.position),
                "of_class": other.category if other is not None else "",
                "of_color": other.color if other is not None else "",
                "of_state": other.state.value if other is not None else "",
            }
        )
    reply["hypotheses"] = hypotheses
    return reply


class TrackingService:
    """The tracking services over the anchor store (module docs).

    Args:
        store: the anchor store (its index is read).
        tracker: the tracker plugged into percept anchoring (for the status counters).
    """

    def __init__(self, store: AnchorStore, tracker: AnchorTracker) -> None:
        self.store = store
        self.tracker = tracker

    def where(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{symbol}`` → where the anchor is or is believed to be (module docs).

        Old symbols of merged anchors resolve to the anchor they were merged into.

        Raises:
            InvalidArguments: missing or unknown arguments.
            AnchorNotFoundError: no anchor has that symbol.
        """
        check_keys(args, ("symbol",))
        symbol = req_str(args, "symbol")
        anchor = self.store.index.get(symbol)
        if anchor is None:
            raise AnchorNotFoundError(symbol)
        return where_reply(anchor, self.store.index)

    def status(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{}`` → the tracker's counters and timings."""
        check_keys(args, ())
        s = self.tracker.stats
        n = max(s.frames, 1)
        return {
            "frames": s.frames,
            "beliefs": s.last_beliefs,
            "beliefs_started": s.beliefs_started,
            "reacquired": s.reacquired,
            "lost": s.lost,
            "estimates": s.estimates,
            "track_ms_mean": 1000.0 * s.seconds / n,
            "track_ms_last": 1000.0 * s.last_seconds,
        }

    def attach(self, hub: Hub) -> None:
        hub.register_service(WHERE_SERVICE, WHERE_TYPE, self.where)
        hub.register_service(STATUS_SERVICE, STATUS_TYPE, self.status)


def tracking_plugin(runtime: Runtime, config: TrackerConfig | None = None) -> TrackingService:
    """Server plugin: track unperceived anchors and serve ``/anchoring/where``.

    Load it after ``perception_plugin``: the tracker is handed to that service's manager
    (and kept in ``runtime.services["tracker"]`` for a perception service made later, which
    may pass it as ``PerceptionService(store, tracker=...)``).
    """
    tracker = AnchorTracker(config)
    runtime.services["tracker"] = tracker
    perception = runtime.services.get("perception")
    if perception is not None:
        perception.manager.tracker = tracker
    else:
        log.warning("no percept anchoring to track for: load tracking_plugin after it")
    service = TrackingService(runtime.store, tracker)
    service.attach(runtime.hub)
    runtime.services["tracking"] = service
    log.info("tracking unperceived anchors; %s answers where they are", WHERE_SERVICE)
    return service

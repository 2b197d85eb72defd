"""Prometheus metrics, collected at scrape time from the hub and the store."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING

from prometheus_client import CollectorRegistry, generate_latest
from prometheus_client.core import CounterMetricFamily, GaugeMetricFamily, Metric
from prometheus_client.registry import Collector

if TYPE_CHECKING:
    from anchoring.store import AnchorStore
    from anchoring.store.supervisor import SupervisorStats
    from server.rosbridge.hub import Hub


Row = tuple[str, str, float]  # name, help text, value


def gauges(rows: Iterable[Row]) -> Iterator[Metric]:
    """One gauge per ``(name, help, value)``."""
    for name, doc, value in rows:
        yield GaugeMetricFamily(name, doc, value=value)


def counters(rows: Iterable[Row]) -> Iterator[Metric]:
    """One counter per ``(name, help, value)`` (exposed as ``name_total``)."""
    for name, doc, value in rows:
        yield CounterMetricFamily(name, doc, value=value)


class _Collector(Collector):
    def __init__(self, hub: Hub, store: AnchorStore, database: SupervisorStats | None) -> None:
        self.hub = hub
        self.store = store
        self.database = database

    def collect(self) -> Iterator[Metric]:
        stats, commits, store = self.hub.stats, self.store.stats, self.store
        yield from gauges(
            (
                ("anchor_server_anchors", "Anchors in the working set", len(store.index)),
                (
                    "anchor_server_categories",
                    "Categories in the anchor space",
                    len(store.index.categories()),
                ),
                ("rosbridge_connections", "Open rosbridge connections", self.hub.connections),
                (
                    "anchor_log_revision",
                    "Sequence number of the last commit applied",
                    store.revision,
                ),
            )
        )
        yield from counters(
            (
                (
                    "rosbridge_connections",
                    "rosbridge connections accepted",
                    stats.connections_total,
                ),
                ("rosbridge_messages_in", "Messages received", stats.messages_in),
                ("rosbridge_messages_out", "Messages sent", stats.messages_out),
                ("rosbridge_service_calls", "Service calls", stats.calls),
                (
                    "rosbridge_service_failures",
                    "Service calls answered result: false",
                    stats.call_failures,
                ),
                (
                    "rosbridge_protocol_errors",
                    "Malformed or refused client messages",
                    stats.protocol_errors,
                ),
                (
                    "rosbridge_internal_errors",
                    "Server bugs caught at the protocol boundary",
                    stats.internal_errors,
                ),
                ("rosbridge_published", "Messages published on topics", stats.published),
                ("anchor_log_commits", "Commits this process appended", commits.commits),
                ("anchor_log_followed", "Commits of other processes applied", commits.followed),
                (
                    "anchor_log_anchor_writes",
                    "Anchor writes in this process's commits",
                    commits.writes,
                ),
                (
                    "anchor_log_retries",
                    "Appends that lost the race for a sequence number",
                    commits.retries,
                ),
                ("anchor_log_rebased", "Updates re-applied on a newer revision", commits.rebased),
                (
                    "anchor_log_refused",
                    "Commits refused for a stale revision (409)",
                    commits.refused,
                ),
                (
                    "anchor_log_vanished",
                    "Rebasable updates dropped: their anchor was deleted",
                    commits.vanished,
                ),
            )
        )
        db = self.database
        if db is not None:  # the embedded database, under its supervisor
            yield GaugeMetricFamily(
                "anchor_database_up", "1 while the embedded database runs", value=int(db.up)
            )
            yield from counters(
                (
                    ("anchor_database_exits", "Times the embedded database exited", db.exits),
                    ("anchor_database_restarts", "Restarts of the embedded database", db.restarts),
                    (
                        "anchor_database_failed_starts",
                        "Restart attempts of the embedded database that failed",
                        db.failed_starts,
                    ),
                )
            )


class Metrics:
    def __init__(
        self, hub: Hub, store: AnchorStore, database: SupervisorStats | None = None
    ) -> None:
        self.registry = CollectorRegistry()
        self.registry.register(_Collector(hub, store, database))

    def add(self, collector: Collector) -> None:
        """Also collect from ``collector`` (a plugin's own counters)."""
        self.registry.register(collector)

    def render(self) -> str:
        return generate_latest(self.registry).decode()

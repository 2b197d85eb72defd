"""roslibpy helpers of the server tests: a subscriber of ``/anchoring/anchors`` that tests
wait on (never on ``sleep``), and a blocking service call."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import roslibpy


class Feed:
    """Collects ``/anchoring/anchors`` messages; waits until a condition holds."""

    def __init__(self, client: roslibpy.Ros) -> None:
        self.messages: list[dict[str, Any]] = []
        self._cond = threading.Condition()
        self.topic = roslibpy.Topic(client, "/anchoring/anchors", "anchoring_msgs/AnchorChange")
        self.topic.subscribe(self._on)

    def _on(self, msg: dict[str, Any]) -> None:
        with self._cond:
            self.messages.append(msg)
            self._cond.notify_all()

    def wait_for(self, check: Callable[[list[dict[str, Any]]], bool], timeout: float = 90) -> None:
        """Block until ``check(messages)`` holds.

        Raises:
            AssertionError: it did not hold within ``timeout`` seconds.
        """
        with self._cond:
            assert self._cond.wait_for(lambda: check(self.messages), timeout), (
                f"/anchoring/anchors: condition not met after {len(self.messages)} messages"
            )


def call(
    client: roslibpy.Ros, service: str, args: dict[str, Any], *, timeout: float = 10
) -> dict[str, Any]:
    """Call ``service`` and return its values (roslibpy raises ``ServiceException`` on a
    ``result: false`` reply)."""
    result: dict[str, Any] = roslibpy.Service(client, service, "any").call(
        roslibpy.ServiceRequest(args), timeout=timeout
    )
    return result

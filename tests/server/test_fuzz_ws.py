"""Fuzzing the rosbridge WebSocket with generated hostile messages (issue 13, item 4).

``hypothesis`` generates batches of frames against a real server process: every op (and
made-up ones) with wrong, missing, huge or deeply nested fields, calls of every service the
server offers with arbitrary arguments, percept messages of any shape, fragments out of
order, duplicated or never finished, CBOR, invalid JSON and binary junk. After each batch,
the connection (or a new one, where the server closed it with a documented code) must
still answer a valid call, the process must be alive, and no traceback may have been
logged. At least 10,000 frames are sent in all.
"""

from __future__ import annotations

import json
import random
from collections.abc import Iterator
from typing import Any, Final

import cbor2
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import ClientConnection, connect

from server.rosbridge.protocol import KNOWN_OPS
from tests.conftest import RunningServer, launch_server

pytestmark = [
    pytest.mark.slow,
    pytest.mark.timeout(1200),
    # the strategies are large; their repr is only ever shown on a failure
    pytest.mark.filterwarnings("ignore:Generating overly large repr"),
]

# Hypothesis draws a batch as one example: 10 messages keep an example within its choice
# budget (100 rich messages overrun it, and generation then crawls)
BATCH: Final = 10
BATCHES: Final = 1_000  # 10,000 messages, more frames (fragments), besides the probes
# Closes the protocol documents for a client's mistakes (PROTOCOL.md): 1007 invalid UTF-8
# in a text frame, 1008 policy (send queue overflow, authentication), 1009 too big.
DOCUMENTED_CLOSES: Final = {1007, 1008, 1009}
FIELDS: Final = (
    "op", "id", "topic", "type", "msg", "service", "args", "throttle_rate", "queue_length",
    "fragment_size", "compression", "latch", "timeout", "values", "result", "data", "num",
    "total", "level", "mac", "client", "dest", "rand", "t", "end", "action", "goal",
    "feedback", "status", "action_type", "feedback_type",
)  # fmt: skip

scalars = (
    st.none()
    | st.booleans()
    | st.integers(min_value=-(2**70), max_value=2**70)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=40)
)
values = st.recursive(
    scalars,
    lambda inner: st.lists(inner, max_size=6) | st.dictionaries(st.text(max_size=12), inner),
    max_leaves=25,
)
ARG_NAMES: Final = ("class", "symbol", "limit", "noun", "verb", "words", "offset", "color", "a")
huge = st.sampled_from([10_000, 300_000, 5_000_000]).map(lambda n: "x" * n)
deep = st.integers(min_value=50, max_value=5_000).map(lambda d: "[" * d + "]" * d)


def _message(names: list[str]) -> st.SearchStrategy[dict[str, Any]]:
    """A message of a known op (or not), with a random subset of the fields any op has."""
    op = st.sampled_from(sorted(KNOWN_OPS)) | st.text(max_size=12) | values
    name = st.sampled_from(names) | st.text(max_size=30)
    field = values | name | huge.map(lambda s: s[:10_000])
    return st.fixed_dictionaries(
        {"op": op},
        optional={
            **{k: field for k in FIELDS[1:]},
            "topic": name,
            "service": name,
            "args": values,
            "msg": values,
        },
    )


def _percepts(names: list[str]) -> st.SearchStrategy[dict[str, Any]]:
    """A publish on /anchoring/percepts with a message of any shape."""
    percept = st.fixed_dictionaries(
        {},
        optional={
            k: values
            for k in ("position", "extent", "color_histogram", "fsum", "category", "synset",
                      "probability", "top_k", "color", "size", "location", "truth", "crop")
        },
    )  # fmt: skip
    msg = st.fixed_dictionaries(
        {}, optional={"header": values, "percepts": st.lists(percept, max_size=4) | values}
    )
    return st.builds(lambda m: {"op": "publish", "topic": "/anchoring/percepts", "msg": m}, msg)


def _calls(services: list[str]) -> st.SearchStrategy[dict[str, Any]]:
    """A call of a real service with arbitrary arguments."""
    return st.builds(
        lambda s, a, i: {"op": "call_service", "service": s, "args": a, "id": i},
        st.sampled_from(services),
        values | st.dictionaries(st.sampled_from(ARG_NAMES), values, max_size=4),
        values,
    )


def _frames(messages: st.SearchStrategy[dict[str, Any]]) -> st.SearchStrategy[list[str | bytes]]:
    """The frames that carry a message: JSON text (Python's, so NaN and Infinity too),
    CBOR, cut short, or split into fragments out of order, duplicated or unfinished."""

    def fragments(m: dict[str, Any], rnd: random.Random) -> list[str | bytes]:
        text = json.dumps(m)
        n = rnd.randint(1, 5)
        size = max(1, len(text) // n)
        parts = [text[i : i + size] for i in range(0, len(text), size)]
        fid = rnd.choice(["f", "g", 7, None])
        out = [
            json.dumps({"op": "fragment", "id": fid, "data": p, "num": k, "total": len(parts)})
            for k, p in enumerate(parts)
        ]
        rnd.shuffle(out)
        if rnd.random() < 0.3:
            out.append(out[0])  # duplicated
        if rnd.random() < 0.3 and len(out) > 1:
            out.pop()  # never finished
        return list(out)

    def encode(m: dict[str, Any], how: int, rnd: random.Random) -> list[str | bytes]:
        if how == 0:
            return [json.dumps(m)]
        if how == 1:
            try:
                return [cbor2.dumps(m)]
            except (TypeError, ValueError, OverflowError):
                return [json.dumps(m)]
        if how == 2:
            text = json.dumps(m)
            return [text[: rnd.randint(0, max(len(text) - 1, 0))]]
        return fragments(m, rnd)

    return st.builds(
        encode, messages, st.integers(min_value=0, max_value=3), st.randoms(use_true_random=False)
    )


junk = st.one_of(
    st.binary(max_size=200).map(lambda b: [b]),
    st.text(max_size=200).map(lambda t: [t]),
    deep.map(lambda d: [d]),
    huge.map(lambda s: [json.dumps({"op": "publish", "topic": "/x", "msg": {"data": s}})]),
)


class Client:
    """A raw WebSocket client that reconnects where the server closed it as documented."""

    def __init__(self, server: RunningServer) -> None:
        self.server = server
        self.closes: list[int] = []
        self.ws = self._connect()
        self.probes = 0

    def _connect(self) -> ClientConnection:
        return connect(self.server.ws, max_size=None, open_timeout=20, legacy=True)

    def send(self, frame: str | bytes) -> None:
        try:
            self.ws.send(frame)
        except ConnectionClosed:
            self._reopen()

    def _reopen(self) -> None:
        code = self.ws.close_code
        assert code in DOCUMENTED_CLOSES, f"closed with {code} {self.ws.close_reason!r}"
        self.closes.append(code)
        self.ws = self._connect()

    def answers(self) -> bool:
        """Whether a valid call is answered (on this connection, or a new one)."""
        self.probes += 1
        probe = f"probe-{self.probes}"
        for _attempt in range(2):
            try:
                self.ws.send(json.dumps({"op": "call_service", "id": probe,
                                         "service": "/rosapi/topics"}))  # fmt: skip
                while True:
                    frame = self.ws.recv(timeout=60)
                    if isinstance(frame, str) and probe in frame:
                        reply = json.loads(frame)
                        return reply.get("id") == probe and reply.get("result") is True
            except ConnectionClosed:
                self._reopen()
        return False


@pytest.fixture(scope="module")
def server(mongo_uri: str) -> Iterator[RunningServer]:
    server = launch_server(mongo_uri, "t_fuzz", ANCHOR_SEED_ANCHORS="300")
    yield server
    server.stop()


@pytest.fixture(scope="module")
def client(server: RunningServer) -> Iterator[Client]:
    client = Client(server)
    yield client
    client.ws.close()


@pytest.fixture(scope="module")
def names(client: Client) -> tuple[list[str], list[str]]:
    """The server's topics and services (from rosapi), to aim at."""
    replies = {}
    for service in ("/rosapi/topics", "/rosapi/services"):
        client.ws.send(json.dumps({"op": "call_service", "id": service, "service": service}))
        while service not in replies:
            reply = json.loads(client.ws.recv(timeout=30))
            replies[reply.get("id")] = reply["values"]
    return replies["/rosapi/topics"]["topics"], replies["/rosapi/services"]["services"]


def test_hostile_frames_never_break_the_server(
    server: RunningServer, client: Client, names: tuple[list[str], list[str]]
) -> None:
    topics, services = names
    everything = [*topics, *services]
    frames = st.one_of(
        _frames(_message(everything)),
        _frames(_calls(services)),
        _frames(_percepts(everything)),
        junk,
    )
    sent = [0]  # frames

    @settings(
        max_examples=BATCHES,
        deadline=None,
        derandomize=True,
        suppress_health_check=list(HealthCheck),
        database=None,
    )
    @given(st.lists(frames, min_size=BATCH, max_size=BATCH))
    def batch(groups: list[list[str | bytes]]) -> None:
        log_start = len(server.log)
        for group in groups:
            for frame in group:
                client.send(frame)
                sent[0] += 1
        assert client.answers(), "a valid call was not answered after the batch"
        assert server.process.poll() is None, "the server died"
        new_log = "\n".join(server.log[log_start:])
        assert "Traceback" not in new_log, new_log[-4000:]
        assert "internal server error" not in new_log, new_log[-4000:]

    batch()
    assert sent[0] >= BATCH * BATCHES

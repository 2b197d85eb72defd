"""call_service to built-in services, and services advertised by clients (relayed)."""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import orjson
import pytest

from server.rosbridge import Hub

pytestmark = pytest.mark.anyio

Connect = Callable[..., Any]


@pytest.mark.parametrize(
    ("call", "expected"),
    [
        (
            {"id": "c1", "service": "/test/add_two_ints", "args": {"a": 2, "b": 3}},
            {"id": "c1", "service": "/test/add_two_ints", "values": {"sum": 5}, "result": True},
        ),
        (
            {"id": 9, "service": "test/echo", "args": {"x": [1, 2]}},
            {"id": 9, "service": "test/echo", "values": {"echo": {"x": [1, 2]}}, "result": True},
        ),
        (
            {"service": "/test/echo"},
            {"service": "/test/echo", "values": {"echo": {}}, "result": True},
        ),
        (
            {"id": "c2", "service": "/test/add_two_ints", "args": {"a": "2"}},
            {
                "id": "c2",
                "service": "/test/add_two_ints",
                "values": "a and b must be integers",
                "result": False,
            },
        ),
        (
            {"id": "c3", "service": "/test/app_failure"},
            {
                "id": "c3",
                "service": "/test/app_failure",
                "values": "no anchor with symbol 'cup-99'",
                "result": False,
            },
        ),
        (
            {"id": "c4", "service": "/no/such"},
            {
                "id": "c4",
                "service": "/no/such",
                "values": "unknown service '/no/such'",
                "result": False,
            },
        ),
    ],
)
async def test_built_in_calls_are_answered(
    connect: Connect, call: dict[str, Any], expected: dict[str, Any]
) -> None:
    client = connect()
    client.send({"op": "call_service", **call})
    assert await client.next() == {"op": "service_response", **expected}


async def test_a_server_bug_is_an_internal_error_logged_once_with_traceback(
    connect: Connect, caplog: pytest.LogCaptureFixture
) -> None:
    client = connect()
    with caplog.at_level(logging.DEBUG, logger="server.rosbridge"):
        client.send({"op": "call_service", "id": "b", "service": "/test/bug"})
        reply = await client.next()
    assert reply["result"] is False
    assert reply["values"].startswith("internal server error (reference E")
    assert "division" not in reply["values"]
    tracebacks = [r for r in caplog.records if r.exc_info]
    assert len(tracebacks) == 1
    assert isinstance(tracebacks[0].exc_info[1], ZeroDivisionError)  # type: ignore[index]


async def test_a_slow_call_does_not_hold_up_the_connection(
    hub: Hub, connect: Connect, gate: Any
) -> None:
    hub.register_service("/test/gate", "test/Gate", gate)
    client = connect()
    client.send({"op": "call_service", "id": "slow", "service": "/test/gate"})
    await gate.entered.wait()
    client.send({"op": "call_service", "id": "fast", "service": "/test/echo"})
    assert (await client.next())["id"] == "fast"
    gate.opened.set()
    assert await client.next() == {
        "op": "service_response",
        "id": "slow",
        "service": "/test/gate",
        "values": {"opened": True},
        "result": True,
    }


async def test_a_call_that_times_out_fails_and_is_cancelled(
    hub: Hub, connect: Connect, gate: Any
) -> None:
    hub.register_service("/test/gate", "test/Gate", gate)
    client = connect()
    client.send({"op": "call_service", "id": "t", "service": "/test/gate", "timeout": 0.01})
    reply = await client.next()
    assert reply["result"] is False
    assert reply["values"] == "service '/test/gate' did not answer within 0.01 s"
    assert gate.cancelled


async def test_a_client_that_disconnects_mid_call_gets_no_reply_and_others_go_on(
    hub: Hub, connect: Connect, gate: Any
) -> None:
    hub.register_service("/test/gate", "test/Gate", gate)
    leaver, stayer = connect(), connect()
    leaver.send({"op": "call_service", "id": "l", "service": "/test/gate"})
    stayer.send({"op": "call_service", "id": "s", "service": "/test/gate"})
    await gate.entered.wait()
    leaver.close()
    gate.opened.set()
    assert (await stayer.next())["id"] == "s"
    stayer.send({"op": "call_service", "id": "again", "service": "/test/echo"})
    assert (await stayer.next())["id"] == "again"
    assert leaver.frames == []
    assert hub.connections == 1


async def test_calls_in_flight_are_limited(
    make_hub: Callable[..., Hub], connect: Connect, gate: Any
) -> None:
    hub = make_hub(max_pending_calls=2)
    hub.register_service("/test/gate", "test/Gate", gate)
    client = connect(on=hub)
    for n in range(3):
        client.send({"op": "call_service", "id": n, "service": "/test/gate"})
    refused = await client.next()
    assert refused["id"] == 2
    assert refused["values"] == "too many calls in flight on this connection (limit 2)"
    gate.opened.set()
    assert {(await client.next())["id"] for _ in range(2)} == {0, 1}


async def test_fragmented_and_cbor_responses(connect: Connect) -> None:
    client = connect()
    client.send(
        {"op": "call_service", "id": "f", "service": "/test/echo", "args": {"t": "x" * 100},
         "fragment_size": 30},
    )  # fmt: skip
    fragments = [await client.next()]
    fragments += [await client.next() for _ in range(fragments[0]["total"] - 1)]
    assert {(f["op"], f["id"]) for f in fragments} == {("fragment", "f")}
    whole = orjson.loads("".join(f["data"] for f in fragments))
    assert whole["values"] == {"echo": {"t": "x" * 100}}
    client.send({"op": "call_service", "id": "c", "service": "/test/echo", "compression": "cbor"})
    assert isinstance(client.frames[-1], bytes)
    assert (await client.next())["values"] == {"echo": {}}


# -- client-provided services -------------------------------------------------------------


def provider_of(connect: Connect, name: str = "/rel/svc") -> Any:
    provider = connect()
    provider.send({"op": "advertise_service", "service": name, "type": "test/Svc"})
    return provider


@pytest.mark.parametrize(
    ("response", "values", "result"),
    [
        ({"values": {"answer": 42}, "result": True}, {"answer": 42}, True),
        ({"values": {"answer": 42}}, {"answer": 42}, True),
        ({"result": True}, {}, True),
        ({"values": "provider said no", "result": False}, "provider said no", False),
        ({"result": False}, "service call failed", False),
        # as rosbridge_server: the provider's flag is not read when it gives object values
        ({"values": {"sum": 2}, "result": False}, {"sum": 2}, True),
        ({"values": {}, "result": False}, {}, True),
        (
            {"values": [1, 2], "result": True},
            "the service provider returned non-object values",
            False,
        ),
    ],
)
async def test_calls_are_relayed_to_the_provider_and_back(
    connect: Connect, response: dict[str, Any], values: object, result: bool
) -> None:
    provider = provider_of(connect)
    caller = connect()
    caller.send({"op": "call_service", "id": "mine", "service": "rel/svc", "args": {"q": 1}})
    request = await provider.next()
    assert request == {
        "op": "call_service",
        "id": "service_request:/rel/svc:1",
        "service": "/rel/svc",
        "args": {"q": 1},
    }
    provider.send({"op": "service_response", "id": request["id"], **response})
    assert await caller.next() == {
        "op": "service_response",
        "id": "mine",
        "service": "rel/svc",
        "values": values,
        "result": result,
    }


async def test_relayed_calls_use_the_providers_spelling(connect: Connect) -> None:
    provider = provider_of(connect, "no_slash")
    connect().send({"op": "call_service", "id": 1, "service": "/no_slash"})
    assert (await provider.next())["service"] == "no_slash"


async def test_a_relayed_call_times_out_and_a_late_answer_is_refused(connect: Connect) -> None:
    provider = provider_of(connect)
    caller = connect()
    caller.send({"op": "call_service", "id": "c", "service": "/rel/svc", "timeout": 0.01})
    request = await provider.next()
    reply = await caller.next()
    assert reply["result"] is False
    assert "did not answer within" in reply["values"]
    provider.send({"op": "service_response", "id": request["id"], "values": {}, "result": True})
    late = await provider.next()
    assert (late["op"], late["level"]) == ("status", "error")
    assert "it may have timed out" in late["msg"]


@pytest.mark.parametrize(
    ("go_away", "reason"),
    [
        (lambda p: p.close(), "the client that provides the service disconnected"),
        (
            lambda p: p.send({"op": "unadvertise_service", "service": "/rel/svc"}),
            "service '/rel/svc' was unadvertised by its provider",
        ),
    ],
)
async def test_callers_fail_cleanly_when_the_provider_goes_away(
    hub: Hub, connect: Connect, go_away: Callable[[Any], None], reason: str
) -> None:
    provider = provider_of(connect)
    caller = connect()
    caller.send({"op": "call_service", "id": "c", "service": "/rel/svc"})
    await provider.next()
    go_away(provider)
    reply = await caller.next()
    assert (reply["result"], reply["values"]) == (False, reason)
    assert hub.service_type("/rel/svc") is None
    caller.send({"op": "call_service", "id": "c2", "service": "/rel/svc"})
    assert (await caller.next())["values"] == "unknown service '/rel/svc'"


async def test_a_provider_answer_after_the_caller_left_is_dropped(connect: Connect) -> None:
    provider = provider_of(connect)
    caller = connect()
    caller.send({"op": "call_service", "id": "c", "service": "/rel/svc"})
    request = await provider.next()
    caller.close()
    provider.send({"op": "service_response", "id": request["id"], "values": {}, "result": True})
    provider.send({"op": "set_level", "level": "info"})
    assert (await provider.next())["msg"] == "status level set to info"
    assert caller.frames == []


async def test_only_the_provider_can_answer_a_relayed_call(connect: Connect) -> None:
    provider = provider_of(connect)
    caller, intruder = connect(), connect()
    caller.send({"op": "call_service", "id": "c", "service": "/rel/svc"})
    request = await provider.next()
    intruder.send({"op": "service_response", "id": request["id"], "values": {"x": 1}})
    assert (await intruder.next())["level"] == "error"
    provider.send({"op": "service_response", "id": request["id"], "values": {"x": 2}})
    assert (await caller.next())["values"] == {"x": 2}


async def test_built_in_services_cannot_be_advertised_by_clients(connect: Connect) -> None:
    client = connect()
    client.send({"op": "advertise_service", "service": "/test/echo", "type": "x/Y"})
    assert await client.next() == {
        "op": "status",
        "level": "error",
        "msg": "service '/test/echo' is provided by the server and cannot be replaced",
    }


async def test_a_second_provider_replaces_the_first(connect: Connect) -> None:
    first = provider_of(connect)
    second = connect()
    second.send({"op": "set_level", "level": "warning"})
    second.send({"op": "advertise_service", "service": "/rel/svc", "type": "test/Svc"})
    assert "replaced" in (await second.next())["msg"]
    connect().send({"op": "call_service", "id": "c", "service": "/rel/svc"})
    assert (await second.next())["op"] == "call_service"
    assert first.frames == []


async def test_a_call_with_args_too_deep_to_relay_is_refused(connect: Connect) -> None:
    provider_of(connect)
    caller = connect()
    deep = '{"d":' * 300 + "1" + "}" * 300
    caller.send(f'{{"op":"call_service","id":"deep","service":"/rel/svc","args":{deep}}}')
    reply = await caller.next()
    assert reply["result"] is False
    assert reply["values"].startswith("args cannot be relayed")

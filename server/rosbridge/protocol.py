"""rosbridge v2 vocabulary: ops, status levels, names, frame decoding and typed requests.

Nothing here does I/O. Incoming frames are decoded into plain dicts (the wire edge), then
each op's fields are read into a frozen record by a ``parse_*`` function that raises
:class:`~server.rosbridge.errors.FieldTypeError` naming the field at fault. Unknown fields
are ignored (rosbridge v2 §1). Outgoing messages are built by the small ``*_message``
functions and encoded by :func:`encode`.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Final, NamedTuple

import orjson

from server.rosbridge.errors import (
    FieldTypeError,
    InvalidMessageError,
    InvalidNameError,
    MessageTooLargeError,
    RosbridgeError,
)

MessageId = str | int | None
"""The optional ``id`` of a message: rosbridge v2 §1 allows a string or an integer."""

Frame = str | bytes
"""One WebSocket message: ``str`` goes out as a text frame, ``bytes`` as a binary frame."""

JSON_OPTIONS: Final = orjson.OPT_SERIALIZE_NUMPY


class Op(StrEnum):
    """Every op of rosbridge v2 (ROSBRIDGE_PROTOCOL.md §2), implemented or not."""

    FRAGMENT = "fragment"
    PNG = "png"
    AUTH = "auth"
    STATUS = "status"
    SET_LEVEL = "set_level"
    ADVERTISE = "advertise"
    UNADVERTISE = "unadvertise"
    PUBLISH = "publish"
    SUBSCRIBE = "subscribe"
    UNSUBSCRIBE = "unsubscribe"
    ADVERTISE_SERVICE = "advertise_service"
    UNADVERTISE_SERVICE = "unadvertise_service"
    CALL_SERVICE = "call_service"
    SERVICE_RESPONSE = "service_response"
    ADVERTISE_ACTION = "advertise_action"
    UNADVERTISE_ACTION = "unadvertise_action"
    SEND_ACTION_GOAL = "send_action_goal"
    CANCEL_ACTION_GOAL = "cancel_action_goal"
    ACTION_FEEDBACK = "action_feedback"
    ACTION_RESULT = "action_result"


KNOWN_OPS: Final = frozenset(op.value for op in Op)


class StatusLevel(StrEnum):
    """Levels of ``status`` messages (rosbridge v2 §3.2 of the ros1 spec).

    A connection at level L receives status messages of level L and the levels above it
    in severity; ``none`` silences them all. The default is ``error``.
    """

    NONE = "none"
    ERROR = "error"
    WARNING = "warning"
    INFO = "info"

    @property
    def rank(self) -> int:
        return _LEVEL_RANK[self]


_LEVEL_RANK: Final = {
    StatusLevel.NONE: 0,
    StatusLevel.ERROR: 1,
    StatusLevel.WARNING: 2,
    StatusLevel.INFO: 3,
}


class Compression(StrEnum):
    """``compression`` values of subscribe and call_service (rosbridge v2 §3.1)."""

    NONE = "none"
    CBOR = "cbor"
    PNG = "png"
    CBOR_RAW = "cbor-raw"


SUPPORTED_COMPRESSIONS: Final = frozenset({Compression.NONE, Compression.CBOR})


# -- names --------------------------------------------------------------------------------

MAX_NAME_LENGTH: Final = 256
_NAME_RE: Final = re.compile(r"^(?:/[A-Za-z0-9_~.\-]+)+$")
_name_cache: dict[str, str] = {}
_NAME_CACHE_LIMIT: Final = 4096


def normalize_name(raw: str) -> str:
    """Return the canonical form of a topic or service name: one leading ``/``.

    roslibjs asks for ``rosapi/topics``; roslibpy for ``/rosapi/topics``: both mean the
    same service. A trailing ``/`` is dropped.

    Raises:
        InvalidNameError: empty, longer than 256 characters, ``//`` inside, or characters
            other than letters, digits and ``_ ~ . -`` between the slashes.
    """
    cached = _name_cache.get(raw)
    if cached is not None:
        return cached
    name = raw if raw.startswith("/") else "/" + raw
    if len(name) > 1 and name.endswith("/"):
        name = name[:-1]
    if len(name) > MAX_NAME_LENGTH or not _NAME_RE.match(name):
        shown = raw if len(raw) <= 80 else raw[:77] + "..."
        raise InvalidNameError(f"invalid name {shown!r}")
    if len(_name_cache) < _NAME_CACHE_LIMIT:
        _name_cache[raw] = name
    return name


def canonical_type(type_name: str) -> str:
    """Return a message/service type without its ROS 2 ``msg``/``srv`` part.

    ``std_msgs/msg/String`` and ``std_msgs/String`` name the same type.
    """
    parts = type_name.split("/")
    if len(parts) == 3 and parts[1] in ("msg", "srv", "action"):
        return f"{parts[0]}/{parts[2]}"
    return type_name


def same_type(a: str, b: str) -> bool:
    """Whether two type names denote the same type (an empty name matches anything)."""
    return not a or not b or canonical_type(a) == canonical_type(b)


# -- decoding -----------------------------------------------------------------------------

_CBOR_MAP_FIRST_BYTES: Final = frozenset(range(0xA0, 0xC0))


def decode_frame(frame: Frame, max_size: int) -> dict[str, Any]:
    """Decode one WebSocket message into a JSON object (a dict).

    Text frames are JSON. Binary frames are JSON in UTF-8 if they start with ``{`` (after
    white space) or CBOR if they start with a CBOR map header (rosbridge v2 §3.1.3).

    Raises:
        MessageTooLargeError: the frame is longer than ``max_size`` bytes.
        InvalidMessageError: not UTF-8, not JSON/CBOR, nested too deeply, or not an object.
    """
    if isinstance(frame, str):
        size = len(frame)
        if size > max_size >> 2 and size <= max_size:
            size = len(frame.encode("utf-8", "surrogatepass"))
        if size > max_size:
            raise MessageTooLargeError(size, max_size)
        try:
            value = orjson.loads(frame)
        except orjson.JSONDecodeError as exc:
            raise InvalidMessageError(_json_error_text(exc)) from None
    else:
        if len(frame) > max_size:
            raise MessageTooLargeError(len(frame), max_size)
        first = frame.lstrip()[:1]
        if first == b"{" or not first:
            try:
                value = orjson.loads(frame)
            except orjson.JSONDecodeError as exc:
                raise InvalidMessageError(_json_error_text(exc)) from None
        elif first[0] in _CBOR_MAP_FIRST_BYTES:
            value = _decode_cbor(frame)
        else:
            raise InvalidMessageError("binary frame is neither a JSON object nor a CBOR map")
    if type(value) is not dict:
        raise InvalidMessageError(f"a message must be a JSON object, got {_json_type(value)}")
    return value


def _decode_cbor(frame: bytes) -> Any:
    try:
        import cbor2  # optional: only binary CBOR clients need it
    except ImportError:
        raise InvalidMessageError("CBOR messages are not supported by this server") from None
    try:
        return cbor2.loads(frame)
    except (cbor2.CBORDecodeError, ValueError, RecursionError) as exc:
        raise InvalidMessageError(f"invalid CBOR: {_short(str(exc))}") from None


def _json_error_text(exc: orjson.JSONDecodeError) -> str:
    text = str(exc)
    if "UTF-8" in text and "BOM" not in text:
        return "invalid UTF-8 in message"
    if "depth limit" in text or "recursion" in text.lower():
        return "invalid JSON: nested too deeply"
    return f"invalid JSON: {_short(text)}"


def _short(text: str, limit: int = 160) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _json_type(value: object) -> str:
    if isinstance(value, list):
        return "an array"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if value is None:
        return "null"
    return type(value).__name__


# -- field readers ------------------------------------------------------------------------


# An integer id is echoed in the replies: it must fit the JSON encoder (orjson: a signed or
# unsigned 64-bit integer). Found by tests/server/test_fuzz_ws.py: a 2**70 id made the
# error reply itself unencodable.
_ID_MIN: Final = -(2**63)
_ID_MAX: Final = 2**64 - 1


def _valid_id(mid: object) -> bool:
    return type(mid) is str or (type(mid) is int and _ID_MIN <= mid <= _ID_MAX)


def read_id(message: Mapping[str, Any], op: str) -> MessageId:
    """Return the message's ``id`` (a string or a 64-bit integer) or ``None``.

    Raises:
        FieldTypeError: ``id`` is of another type, or an integer beyond 64 bits.
    """
    mid = message.get("id")
    if mid is None or _valid_id(mid):
        return mid
    raise FieldTypeError(op, "id", "a string or a 64-bit integer")


def safe_id(message: Mapping[str, Any]) -> MessageId:
    """The ``id`` of a message if it has a valid one, else ``None`` (never raises)."""
    mid = message.get("id")
    return mid if _valid_id(mid) else None


def _req_str(message: Mapping[str, Any], op: str, field: str) -> str:
    value = message.get(field)
    if type(value) is not str:
        raise FieldTypeError(op, field, "a string")
    return value


def _opt_str(message: Mapping[str, Any], op: str, field: str) -> str | None:
    value = message.get(field)
    if value is None or type(value) is str:
        return value
    raise FieldTypeError(op, field, "a string")


def _opt_int(message: Mapping[str, Any], op: str, field: str, *, minimum: int = 0) -> int | None:
    value = message.get(field)
    if value is None:
        return None
    if type(value) is float and value.is_integer():
        value = int(value)
    if type(value) is not int or value < minimum:
        raise FieldTypeError(op, field, f"an integer >= {minimum}")
    return value


def _opt_float(message: Mapping[str, Any], op: str, field: str) -> float | None:
    value = message.get(field)
    if value is None:
        return None
    if type(value) is int or type(value) is float:
        return float(value)
    raise FieldTypeError(op, field, "a number")


def _opt_bool(message: Mapping[str, Any], op: str, field: str, default: bool) -> bool:
    value = message.get(field)
    if value is None:
        return default
    if type(value) is not bool:
        raise FieldTypeError(op, field, "a boolean")
    return value


def _name(message: Mapping[str, Any], op: str, field: str) -> tuple[str, str]:
    spelling = _req_str(message, op, field)
    return spelling, normalize_name(spelling)


def _compression(message: Mapping[str, Any], op: str) -> Compression:
    value = message.get("compression")
    if value is None:
        return Compression.NONE
    if type(value) is str:
        try:
            return Compression(value)
        except ValueError:
            pass
    raise FieldTypeError(op, "compression", "one of 'none', 'cbor', 'png', 'cbor-raw'")


# -- typed requests -----------------------------------------------------------------------


class CallService(NamedTuple):
    """``call_service`` (§3.3.6 ros1 / §3.2.8 ros2 spec).

    A NamedTuple rather than a frozen dataclass: it is built on every call (the hot path)
    and a tuple is several times cheaper to create.
    """

    id: MessageId
    service: str  # as the client spelled it: echoed in the response
    name: str  # normalised
    args: dict[str, Any]
    timeout: float | None
    fragment_size: int | None
    compression: Compression


def parse_call_service(message: Mapping[str, Any]) -> CallService:
    """Read a ``call_service``. ``args`` may be an object, or an empty list / absent (= {}).

    Raises:
        FieldTypeError: a field has the wrong type.
        InvalidNameError: the service name is not a ROS name.
    """
    # Field reads are inlined: this runs on every call.
    op = Op.CALL_SERVICE
    get = message.get
    mid = get("id")
    if mid is not None and type(mid) is not str and not _valid_id(mid):
        raise FieldTypeError(op, "id", "a string or a 64-bit integer")
    service = get("service")
    if type(service) is not str:
        raise FieldTypeError(op, "service", "a string")
    name = _name_cache.get(service) or normalize_name(service)
    args = get("args")
    if type(args) is not dict:
        if args is None or args == []:
            args = {}
        else:
            raise FieldTypeError(op, "args", "an object")
    timeout = get("timeout")
    fragment_size = get("fragment_size")
    compression = get("compression")
    return CallService(
        mid,
        service,
        name,
        args,
        None if timeout is None else _opt_float(message, op, "timeout"),
        None if fragment_size is None else _opt_int(message, op, "fragment_size", minimum=1),
        Compression.NONE if compression is None else _compression(message, op),
    )


@dataclass(frozen=True, slots=True)
class ServiceResponse:
    """``service_response`` from a client that advertised a service."""

    id: MessageId
    service: str | None
    values: Any
    result: bool


def parse_service_response(message: Mapping[str, Any]) -> ServiceResponse:
    """Read a ``service_response``; ``result`` other than ``false`` counts as success.

    Raises:
        FieldTypeError: ``id`` is missing or of the wrong type.
    """
    op = Op.SERVICE_RESPONSE
    mid = read_id(message, op)
    if mid is None:
        raise FieldTypeError(op, "id", "the id of the call_service being answered")
    service = message.get("service")
    return ServiceResponse(
        id=mid,
        service=service if type(service) is str else None,
        values=message.get("values"),
        result=message.get("result") is not False,
    )


@dataclass(frozen=True, slots=True)
class AdvertiseService:
    service: str
    name: str
    type: str


def parse_advertise_service(message: Mapping[str, Any]) -> AdvertiseService:
    """Read an ``advertise_service``.

    Raises:
        FieldTypeError: ``service`` or ``type`` is missing or not a string.
        InvalidNameError: the service name is not a ROS name.
    """
    op = Op.ADVERTISE_SERVICE
    service, name = _name(message, op, "service")
    return AdvertiseService(service=service, name=name, type=_req_str(message, op, "type"))


@dataclass(frozen=True, slots=True)
class UnadvertiseService:
    service: str
    name: str


def parse_unadvertise_service(message: Mapping[str, Any]) -> UnadvertiseService:
    """Read an ``unadvertise_service``.

    Raises:
        FieldTypeError: ``service`` is missing or not a string.
        InvalidNameError: the service name is not a ROS name.
    """
    service, name = _name(message, Op.UNADVERTISE_SERVICE, "service")
    return UnadvertiseService(service=service, name=name)


@dataclass(frozen=True, slots=True)
class Advertise:
    id: MessageId
    topic: str
    name: str
    type: str
    latch: bool


def parse_advertise(message: Mapping[str, Any]) -> Advertise:
    """Read an ``advertise``.

    Raises:
        FieldTypeError: ``topic`` or ``type`` is missing or not a string.
        InvalidNameError: the topic name is not a ROS name.
    """
    op = Op.ADVERTISE
    topic, name = _name(message, op, "topic")
    return Advertise(
        id=read_id(message, op),
        topic=topic,
        name=name,
        type=_req_str(message, op, "type"),
        latch=_opt_bool(message, op, "latch", False),
    )


@dataclass(frozen=True, slots=True)
class Unadvertise:
    id: MessageId
    topic: str
    name: str


def parse_unadvertise(message: Mapping[str, Any]) -> Unadvertise:
    """Read an ``unadvertise``.

    Raises:
        FieldTypeError: ``topic`` is missing or not a string.
        InvalidNameError: the topic name is not a ROS name.
    """
    op = Op.UNADVERTISE
    topic, name = _name(message, op, "topic")
    return Unadvertise(id=read_id(message, op), topic=topic, name=name)


@dataclass(frozen=True, slots=True)
class Publish:
    id: MessageId
    topic: str
    name: str
    msg: dict[str, Any]
    latch: bool


def parse_publish(message: Mapping[str, Any]) -> Publish:
    """Read a ``publish``; ``msg`` must be an object.

    Raises:
        FieldTypeError: ``topic`` is not a string or ``msg`` not an object.
        InvalidNameError: the topic name is not a ROS name.
    """
    op = Op.PUBLISH
    topic, name = _name(message, op, "topic")
    msg = message.get("msg")
    if type(msg) is not dict:
        raise FieldTypeError(op, "msg", "an object")
    return Publish(
        id=read_id(message, op),
        topic=topic,
        name=name,
        msg=msg,
        latch=_opt_bool(message, op, "latch", False),
    )


@dataclass(frozen=True, slots=True)
class Subscribe:
    id: MessageId
    topic: str
    name: str
    type: str | None
    throttle_rate: int  # ms between messages; 0: no throttling
    queue_length: int  # 0: no queue
    fragment_size: int | None
    compression: Compression


def parse_subscribe(message: Mapping[str, Any]) -> Subscribe:
    """Read a ``subscribe``.

    Raises:
        FieldTypeError: a field has the wrong type or a negative count.
        InvalidNameError: the topic name is not a ROS name.
    """
    op = Op.SUBSCRIBE
    topic, name = _name(message, op, "topic")
    return Subscribe(
        id=read_id(message, op),
        topic=topic,
        name=name,
        type=_opt_str(message, op, "type") or None,
        throttle_rate=_opt_int(message, op, "throttle_rate") or 0,
        queue_length=_opt_int(message, op, "queue_length") or 0,
        fragment_size=_opt_int(message, op, "fragment_size", minimum=1),
        compression=_compression(message, op),
    )


@dataclass(frozen=True, slots=True)
class Unsubscribe:
    id: MessageId
    topic: str
    name: str


def parse_unsubscribe(message: Mapping[str, Any]) -> Unsubscribe:
    """Read an ``unsubscribe``.

    Raises:
        FieldTypeError: ``topic`` is missing or not a string.
        InvalidNameError: the topic name is not a ROS name.
    """
    op = Op.UNSUBSCRIBE
    topic, name = _name(message, op, "topic")
    return Unsubscribe(id=read_id(message, op), topic=topic, name=name)


@dataclass(frozen=True, slots=True)
class SetLevel:
    id: MessageId
    level: StatusLevel


def parse_set_level(message: Mapping[str, Any]) -> SetLevel:
    """Read a ``set_level``.

    Raises:
        FieldTypeError: ``level`` is not one of none, error, warning, info.
    """
    op = Op.SET_LEVEL
    level = message.get("level")
    try:
        if type(level) is not str:
            raise ValueError(level)
        parsed = StatusLevel(level)
    except ValueError:
        raise FieldTypeError(op, "level", "one of 'none', 'error', 'warning', 'info'") from None
    return SetLevel(id=read_id(message, op), level=parsed)


@dataclass(frozen=True, slots=True)
class Auth:
    """``auth`` (rosbridge ros1 spec §3.3): a rosauth MAC, or a plain shared token."""

    mac: str
    client: str | None
    dest: str | None
    rand: str | None
    t: float | None
    level: str | None
    end: float | None

    @property
    def is_plain_token(self) -> bool:
        return self.rand is None and self.t is None and self.end is None


def _time_field(message: Mapping[str, Any], field: str) -> float | None:
    value = message.get(field)
    if isinstance(value, dict):  # a ROS time {secs, nsecs} or {sec, nanosec}
        value = value.get("secs", value.get("sec"))
    if value is None:
        return None
    if type(value) is int or type(value) is float:
        return float(value)
    raise FieldTypeError(Op.AUTH, field, "a time in seconds")


def parse_auth(message: Mapping[str, Any]) -> Auth:
    """Read an ``auth``.

    Raises:
        FieldTypeError: ``mac`` is missing, or a field has the wrong type.
    """
    op = Op.AUTH
    return Auth(
        mac=_req_str(message, op, "mac"),
        client=_opt_str(message, op, "client"),
        dest=_opt_str(message, op, "dest"),
        rand=_opt_str(message, op, "rand"),
        t=_time_field(message, "t"),
        level=_opt_str(message, op, "level"),
        end=_time_field(message, "end"),
    )


@dataclass(frozen=True, slots=True)
class Fragment:
    """``fragment`` (§3.1.1): one piece of a JSON message split into ``total`` strings."""

    id: str | int
    data: str
    num: int
    total: int


def parse_fragment(message: Mapping[str, Any]) -> Fragment:
    """Read a ``fragment``.

    Raises:
        FieldTypeError: ``id`` missing, ``data`` not a string, ``num``/``total`` not
            non-negative integers (``total`` at least 1).
    """
    op = Op.FRAGMENT
    mid = read_id(message, op)
    if mid is None:
        raise FieldTypeError(op, "id", "a string or a 64-bit integer")
    data = _req_str(message, op, "data")
    num = _opt_int(message, op, "num")
    if num is None:
        raise FieldTypeError(op, "num", "an integer >= 0")
    total = _opt_int(message, op, "total", minimum=1)
    if total is None:
        raise FieldTypeError(op, "total", "an integer >= 1")
    return Fragment(id=mid, data=data, num=num, total=total)


# -- outgoing -----------------------------------------------------------------------------


class EncodingError(RosbridgeError):
    """A message cannot be encoded (not JSON-serialisable, or nested deeper than 254)."""


def service_response_message(
    mid: MessageId, service: str, values: Any, result: bool
) -> dict[str, Any]:
    """``{"op":"service_response","id":..,"service":..,"values":..,"result":..}``.

    ``id`` is left out when the call had none.
    """
    if mid is None:
        return {"op": "service_response", "service": service, "values": values, "result": result}
    return {
        "op": "service_response",
        "id": mid,
        "service": service,
        "values": values,
        "result": result,
    }


def publish_message(topic: str, msg: Any) -> dict[str, Any]:
    """Exactly ``{"op":"publish","topic":T,"msg":M}``, as roslibpy and roslibjs expect."""
    return {"op": "publish", "topic": topic, "msg": msg}


def call_service_message(mid: str, service: str, args: Mapping[str, Any]) -> dict[str, Any]:
    """A ``call_service`` relayed to the client that advertised ``service``."""
    return {"op": "call_service", "id": mid, "service": service, "args": args}


def status_message(level: StatusLevel, text: str, mid: MessageId) -> dict[str, Any]:
    """``{"op":"status","level":..,"msg":..}`` with the ``id`` of the op it is about."""
    if mid is None:
        return {"op": "status", "level": level.value, "msg": text}
    return {"op": "status", "id": mid, "level": level.value, "msg": text}


def encode_json(message: Any) -> str:
    """Encode a message as JSON text.

    Raises:
        EncodingError: a value is not JSON-serialisable or nests deeper than 254 levels.
    """
    try:
        return orjson.dumps(message, option=JSON_OPTIONS).decode()
    except TypeError as exc:  # orjson.JSONEncodeError is a TypeError
        raise EncodingError(f"cannot encode message: {exc}") from exc


def encode_cbor(message: Any) -> bytes:
    """Encode a message as CBOR (rosbridge v2 §3.1.3) for a binary frame.

    Raises:
        EncodingError: cbor2 is not installed or a value is not serialisable.
    """
    try:
        import cbor2  # optional dependency
    except ImportError as exc:
        raise EncodingError("CBOR compression needs the cbor2 package") from exc
    try:
        # Round-trip through orjson so numpy arrays and dataclasses encode as in JSON.
        return cbor2.dumps(orjson.loads(orjson.dumps(message, option=JSON_OPTIONS)))
    except (TypeError, ValueError) as exc:
        raise EncodingError(f"cannot encode message: {exc}") from exc


def cbor_available() -> bool:
    """Whether the optional cbor2 package is installed."""
    try:
        import cbor2  # noqa: F401
    except ImportError:
        return False
    return True


def fragment_frames(text: str, size: int, mid: str | int) -> list[str]:
    """Split a JSON text into ``fragment`` messages of at most ``size`` characters of data.

    rosbridge v2 §3.1.1: the ``data`` of the fragments, concatenated in ``num`` order, is
    the original JSON text.
    """
    chunks = [text[i : i + size] for i in range(0, len(text), size)] or [""]
    total = len(chunks)
    return [
        orjson.dumps(
            {"op": "fragment", "id": mid, "data": chunk, "num": num, "total": total}
        ).decode()
        for num, chunk in enumerate(chunks)
    ]

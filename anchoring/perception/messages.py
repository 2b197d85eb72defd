"""JSON codec of percept messages, as an external perception node publishes them.

Topic ``/anchoring/percepts`` (rosbridge ``publish``); message type
``anchoring_msgs/PerceptArray``::

    {"header": {"stamp": {"sec": 1700000000, "nanosec": 500000000}, "frame_id": "map"},
     "percepts": [{"class": "coffee_mug", "synset": "coffee_mug.n.01", "probability": 0.83,
                   "position": {"x": 0.4, "y": -0.1, "z": 0.8},
                   "extent": {"x": 0.09, "y": 0.08, "z": 0.1},
                   "color_histogram": [256 numbers], "fsum": [256 numbers],
                   "color": "red", "size": "small", "location": "table",
                   "top_k": [{"class": "cup", "synset": "cup.n.01", "probability": 0.1}]}]}

``stamp`` also accepts ROS 1 ``{"secs", "nsecs"}`` or a number of seconds. ``class``,
``synset``, ``probability``, ``color``, ``size``, ``location`` and ``top_k`` are optional
(an unclassified percept has no class). ``color_histogram`` is the (16, 4, 4) HSV histogram
flattened in C order (hue major; OpenCV ranges H [0, 180), S, V [0, 256)); it must be
non-negative and is renormalised to sum to 1 (a sum off by more than 1% is an error).
``fsum`` is the (32, 8) f-sum flattened in C order (byte major, most significant bit
first), each entry in [0, 1]. Unknown fields are ignored. Every validation error raises
:class:`~anchoring.errors.InvalidAnchorError` naming the offending field.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from anchoring.errors import InvalidAnchorError
from anchoring.model import (
    COLOR_HIST_BINS,
    FSUM_SHAPE,
    ColorName,
    SizeName,
    Vec3,
    normalize_category,
)
from anchoring.perception.percept import Classification, Percept, PerceptAttributes

TOPIC: Final = "/anchoring/percepts"
MESSAGE_TYPE: Final = "anchoring_msgs/PerceptArray"
MAX_PERCEPTS: Final = 1000
_HIST_LEN: Final = int(np.prod(COLOR_HIST_BINS))
_FSUM_LEN: Final = int(np.prod(FSUM_SHAPE))


@dataclass(frozen=True, slots=True, eq=False)
class PerceptMessage:
    """A decoded percept message: time stamp (seconds), frame and percept attributes."""

    stamp: float
    frame_id: str
    percepts: tuple[PerceptAttributes, ...]
    partition: str = ""  # the room, house or robot the stream belongs to ("" for none)


def _fail(path: str, why: str) -> InvalidAnchorError:
    return InvalidAnchorError(f"{path}: {why}")


def _number(value: Any, path: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _fail(path, f"expected a number, got {type(value).__name__}")
    f = float(value)
    if not math.isfinite(f):
        raise _fail(path, "must be finite")
    return f


def _vec3(value: Any, path: str) -> Vec3:
    if not isinstance(value, Mapping):
        raise _fail(path, "expected an object {x, y, z}")
    try:
        return (
            _number(value["x"], f"{path}.x"),
            _number(value["y"], f"{path}.y"),
            _number(value["z"], f"{path}.z"),
        )
    except KeyError as exc:
        raise _fail(path, f"missing {exc.args[0]!r}") from exc


def _array(value: Any, path: str, length: int) -> np.ndarray[Any, np.dtype[np.float32]]:
    if not isinstance(value, Sequence) or isinstance(value, str | bytes):
        raise _fail(path, f"expected a list of {length} numbers")
    if len(value) != length:
        raise _fail(path, f"expected {length} numbers, got {len(value)}")
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise _fail(path, "expected numbers only") from exc
    if arr.shape != (length,) or not np.isfinite(arr).all():
        raise _fail(path, "expected finite numbers only")
    return arr.astype(np.float32)


def _stamp(value: Any, path: str) -> float:
    if value is None:
        return 0.0
    if isinstance(value, int | float) and not isinstance(value, bool):
        return _number(value, path)
    if isinstance(value, Mapping):
        if "sec" in value:
            return (
                _number(value["sec"], f"{path}.sec")
                + _number(value.get("nanosec", 0), f"{path}.nanosec") * 1e-9
            )
        if "secs" in value:
            return (
                _number(value["secs"], f"{path}.secs")
                + _number(value.get("nsecs", 0), f"{path}.nsecs") * 1e-9
            )
    raise _fail(path, "expected {sec, nanosec}, {secs, nsecs} or seconds")


def _symbol(value: Any, path: str, enum: type[ColorName] | type[SizeName]) -> Any:
    if value is None or value == "":
        return None
    try:
        return enum(str(value).lower())
    except ValueError as exc:
        allowed = ", ".join(e.value for e in enum)
        raise _fail(path, f"{value!r} is not one of {allowed}") from exc


def _category(value: Any, path: str) -> str:
    if value is None or value == "":
        return ""
    if not isinstance(value, str):
        raise _fail(path, "expected a string")
    try:
        return normalize_category(value)
    except InvalidAnchorError as exc:
        raise _fail(path, str(exc)) from exc


def _probability(value: Any, path: str) -> float:
    p = _number(value, path)
    if not 0.0 <= p <= 1.0:
        raise _fail(path, f"must be in [0, 1], got {p}")
    return p


def decode_percept(doc: Any, path: str = "percept") -> PerceptAttributes:
    """Decode one percept object.

    Raises:
        InvalidAnchorError: a field is missing or invalid (the message names it).
    """
    if not isinstance(doc, Mapping):
        raise _fail(path, "expected an object")
    for key in ("position", "extent", "color_histogram", "fsum"):
        if key not in doc:
            raise _fail(path, f"missing {key!r}")
    position = _vec3(doc["position"], f"{path}.position")
    extent = _vec3(doc["extent"], f"{path}.extent")
    if min(extent) < 0:
        raise _fail(f"{path}.extent", "side lengths must not be negative")
    hist = _array(doc["color_histogram"], f"{path}.color_histogram", _HIST_LEN)
    if (hist < 0).any():
        raise _fail(f"{path}.color_histogram", "must not be negative")
    total = float(hist.sum(dtype=np.float64))
    if abs(total - 1.0) > 0.01:
        raise _fail(f"{path}.color_histogram", f"must sum to 1, sums to {total:.4f}")
    hist = (hist / total).astype(np.float32).reshape(COLOR_HIST_BINS)
    fsum = _array(doc["fsum"], f"{path}.fsum", _FSUM_LEN)
    if (fsum < 0).any() or (fsum > 1).any():
        raise _fail(f"{path}.fsum", "entries must be in [0, 1]")
    fsum = fsum.reshape(FSUM_SHAPE)
    category = _category(doc.get("class"), f"{path}.class")
    synset = doc.get("synset") or ""
    if not isinstance(synset, str):
        raise _fail(f"{path}.synset", "expected a string")
    probability = _probability(
        doc.get("probability", 1.0 if category else 0.0), f"{path}.probability"
    )
    top: list[Classification] = []
    raw_top = doc.get("top_k") or []
    if not isinstance(raw_top, Sequence) or isinstance(raw_top, str):
        raise _fail(f"{path}.top_k", "expected a list")
    for i, item in enumerate(raw_top):
        ip = f"{path}.top_k[{i}]"
        if not isinstance(item, Mapping) or "class" not in item:
            raise _fail(ip, "expected an object with 'class'")
        top.append(
            Classification(
                _category(item["class"], f"{ip}.class"),
                str(item.get("synset") or ""),
                _probability(item.get("probability", 0.0), f"{ip}.probability"),
            )
        )
    location = doc.get("location") or ""
    if not isinstance(location, str):
        raise _fail(f"{path}.location", "expected a string")
    return PerceptAttributes(
        position,
        extent,
        hist,
        fsum,
        category,
        synset,
        probability,
        tuple(top),
        _symbol(doc.get("color"), f"{path}.color", ColorName),
        _symbol(doc.get("size"), f"{path}.size", SizeName),
        location,
    )


def decode_message(doc: Any) -> PerceptMessage:
    """Decode a ``/anchoring/percepts`` message (the rosbridge ``msg`` object).

    Raises:
        InvalidAnchorError: the message or one of its percepts is invalid.
    """
    if not isinstance(doc, Mapping):
        raise _fail("msg", "expected an object")
    header = doc.get("header") or {}
    if not isinstance(header, Mapping):
        raise _fail("header", "expected an object")
    frame_id = header.get("frame_id", "")
    if not isinstance(frame_id, str):
        raise _fail("header.frame_id", "expected a string")
    stamp = _stamp(header.get("stamp"), "header.stamp")
    raw = doc.get("percepts")
    if not isinstance(raw, Sequence) or isinstance(raw, str | bytes):
        raise _fail("percepts", "expected a list")
    if len(raw) > MAX_PERCEPTS:
        raise _fail("percepts", f"at most {MAX_PERCEPTS} percepts per message, got {len(raw)}")
    partition = doc.get("partition", "")
    if not isinstance(partition, str) or len(partition) > 200:
        raise _fail("partition", "expected a string of at most 200 characters")
    return PerceptMessage(
        stamp,
        frame_id,
        tuple(decode_percept(p, f"percepts[{i}]") for i, p in enumerate(raw)),
        partition.strip(),
    )


def _round(values: np.ndarray[Any, np.dtype[np.float32]], digits: int) -> list[float]:
    return [round(float(v), digits) for v in values.ravel()]


def encode_percept(p: PerceptAttributes | Percept, *, digits: int = 6) -> dict[str, Any]:
    """The JSON object of one percept (arrays rounded to ``digits`` decimals)."""
    a = p.attributes if isinstance(p, Percept) else p
    doc: dict[str, Any] = {
        "position": dict(zip("xyz", (float(v) for v in a.position), strict=True)),
        "extent": dict(zip("xyz", (float(v) for v in a.extent), strict=True)),
        "color_histogram": _round(a.color_histogram, digits),
        "fsum": _round(a.fsum, digits),
    }
    if a.category:
        doc["class"] = a.category
        doc["synset"] = a.synset
        doc["probability"] = float(a.probability)
    if a.top_k:
        doc["top_k"] = [
            {"class": c.category, "synset": c.synset, "probability": c.probability} for c in a.top_k
        ]
    if a.color is not None:
        doc["color"] = a.color.value
    if a.size is not None:
        doc["size"] = a.size.value
    if a.location:
        doc["location"] = a.location
    return doc


def encode_message(
    percepts: Sequence[PerceptAttributes | Percept],
    *,
    stamp: float = 0.0,
    frame_id: str = "camera",
    digits: int = 6,
    partition: str = "",
) -> dict[str, Any]:
    """The ``msg`` object of a ``/anchoring/percepts`` message (ROS 2 style stamp)."""
    sec = math.floor(stamp)
    msg: dict[str, Any] = {
        "header": {
            "stamp": {"sec": int(sec), "nanosec": round((stamp - sec) * 1e9) % 1_000_000_000},
            "frame_id": frame_id,
        },
        "percepts": [encode_percept(p, digits=digits) for p in percepts],
    }
    if partition:
        msg["partition"] = partition
    return msg


def publish_op(
    percepts: Sequence[PerceptAttributes | Percept], *, stamp: float = 0.0, frame_id: str = "camera"
) -> dict[str, Any]:
    """The rosbridge v2 ``publish`` operation carrying the percepts (rosbridge v2 §3.4.3)."""
    return {
        "op": "publish",
        "topic": TOPIC,
        "msg": encode_message(percepts, stamp=stamp, frame_id=frame_id),
    }

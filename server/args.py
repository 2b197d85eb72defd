"""Validation of service arguments (``call_service`` ``args``) into typed values.

Like rosbridge populating a ROS request message from a dict, unknown argument names are an
error (a typo such as ``colour`` would otherwise silently match everything).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

from server.rosbridge.errors import InvalidArguments


def check_keys(args: Mapping[str, Any], allowed: Iterable[str]) -> None:
    """Raise :class:`InvalidArguments` for argument names outside ``allowed``."""
    allowed = allowed if isinstance(allowed, (set, frozenset)) else set(allowed)
    if any(k not in allowed for k in args):
        unknown = sorted(k for k in args if k not in allowed)
        raise InvalidArguments(
            f"unknown argument(s) {', '.join(map(repr, unknown))}; "
            f"expected some of: {', '.join(sorted(allowed))}"
        )


def opt_str(args: Mapping[str, Any], name: str, *, max_length: int = 200) -> str | None:
    """An optional string argument; empty strings count as absent (ROS messages have no null).

    Raises:
        InvalidArguments: not a string, or longer than ``max_length``.
    """
    value = args.get(name)
    if value is None or value == "":
        return None
    if not isinstance(value, str):
        raise InvalidArguments(f"{name!r} must be a string, got {type(value).__name__}")
    if len(value) > max_length:
        raise InvalidArguments(f"{name!r} is longer than {max_length} characters")
    return value.strip()


def req_str(args: Mapping[str, Any], name: str, *, max_length: int = 200) -> str:
    """A required string argument.

    Raises:
        InvalidArguments: missing, empty, not a string, or too long.
    """
    value = opt_str(args, name, max_length=max_length)
    if value is None:
        raise InvalidArguments(f"{name!r} is required")
    return value


def opt_int(
    args: Mapping[str, Any], name: str, *, default: int | None, low: int, high: int
) -> int | None:
    """An optional integer argument in ``[low, high]``; 0 means "default" for ``limit``-like
    arguments only when ``low`` > 0 (ROS clients send 0 for unset integer fields).

    Raises:
        InvalidArguments: not an integer, or out of range.
    """
    value = args.get(name)
    if value is None or (value == 0 and low > 0 and not isinstance(value, bool)):
        return default
    if isinstance(value, bool) or not isinstance(value, int):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise InvalidArguments(f"{name!r} must be an integer, got {type(value).__name__}")
    if not low <= value <= high:
        raise InvalidArguments(f"{name!r} must be between {low} and {high}, got {value}")
    return value


def opt_float(args: Mapping[str, Any], name: str, *, default: float) -> float:
    """An optional finite number.

    Raises:
        InvalidArguments: not a number, or not finite.
    """
    value = args.get(name)
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidArguments(f"{name!r} must be a number, got {type(value).__name__}")
    if not math.isfinite(value):
        raise InvalidArguments(f"{name!r} must be finite, got {value}")
    return float(value)


def opt_bool(args: Mapping[str, Any], name: str, *, default: bool = False) -> bool:
    """An optional boolean argument.

    Raises:
        InvalidArguments: not a boolean.
    """
    value = args.get(name)
    if value is None:
        return default
    if not isinstance(value, bool):
        raise InvalidArguments(f"{name!r} must be true or false, got {type(value).__name__}")
    return value

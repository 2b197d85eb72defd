"""Checks that a document has a shape FerretDB v1 stores (DESIGN.md "MongoDB")."""

from __future__ import annotations

from typing import Any


def nested_arrays(value: Any) -> bool:
    """Whether an array sits directly inside an array anywhere in ``value`` (refused)."""
    if isinstance(value, list):
        return any(isinstance(v, list) or nested_arrays(v) for v in value)
    if isinstance(value, dict):
        return any(nested_arrays(v) for v in value.values())
    return False


def dotted_keys(value: Any) -> bool:
    """Whether a field name anywhere in ``value`` has a dot (refused; class symbols do)."""
    if isinstance(value, dict):
        return any("." in k or dotted_keys(v) for k, v in value.items())
    if isinstance(value, list):
        return any(dotted_keys(v) for v in value)
    return False

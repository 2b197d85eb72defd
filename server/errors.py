"""The one place where the packages' exceptions become wire replies and HTTP errors.

rosbridge: the hub calls :func:`wire_text` for exceptions raised by built-in services; a
known exception becomes ``service_response`` ``result: false`` with this text, anything
else an internal error (logged with its traceback, a reference on the wire).
REST: :func:`install_handlers` maps the same exceptions to HTTP status codes.
"""

from __future__ import annotations

import logging

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse

from anchoring.errors import (
    AnchoringError,
    AnchorNotFoundError,
    ConflictError,
    DuplicateSymbolError,
    InvalidAnchorError,
    StoreError,
    StoreUnavailableError,
)
from server.rosbridge.errors import InvalidArguments, ServiceFailed

log = logging.getLogger(__name__)

_STATUS: list[tuple[type[Exception], int]] = [
    (AnchorNotFoundError, 404),
    (DuplicateSymbolError, 409),
    (ConflictError, 409),
    (InvalidAnchorError, 422),
    (InvalidArguments, 422),
    (StoreUnavailableError, 503),
    (StoreError, 502),
    (ServiceFailed, 400),
    (AnchoringError, 400),
]

_EXTRA: list[tuple[type[Exception], int]] = []


def register(exc_type: type[Exception], status: int) -> None:
    """Let another package (semantic) declare one of its exceptions as a client-facing error."""
    _EXTRA.append((exc_type, status))


def _lookup(exc: BaseException) -> int | None:
    for exc_type, status in (*_EXTRA, *_STATUS):
        if isinstance(exc, exc_type):
            return status
    return None


def wire_text(exc: BaseException) -> str | None:
    """The human-readable failure text of an expected exception, else ``None``."""
    if _lookup(exc) is None:
        return None
    if isinstance(exc, StoreUnavailableError):
        log.warning("%s", exc)
        return "the anchor database is unavailable right now; try again shortly"
    return str(exc)


def install_handlers(app: FastAPI) -> None:
    """Map the expected exceptions to JSON error responses ``{"detail": text}``."""

    async def handle(request: Request, exc: Exception) -> JSONResponse:
        status = _lookup(exc)
        if status is None:  # pragma: no cover - FastAPI routes only known types here
            raise exc
        return JSONResponse({"detail": wire_text(exc)}, status_code=status)

    for exc_type in {t for t, _ in _STATUS}:
        app.add_exception_handler(exc_type, handle)
    for exc_type, _ in _EXTRA:
        app.add_exception_handler(exc_type, handle)

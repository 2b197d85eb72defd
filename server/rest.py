"""REST endpoints over the anchor space (same port as the WebSocket; docs at ``/docs``).

``GET /anchors`` (filters, paging), ``GET /anchors/{symbol}``, ``POST /anchors`` (create an
anchor from a symbolic description and attributes: for simulations, tests and other
perception systems), ``DELETE /anchors/{symbol}``, ``GET /stats``, ``GET /health``,
``GET /metrics`` (Prometheus text).
"""

from __future__ import annotations

import time
from typing import Annotated, Any

import numpy as np
from fastapi import APIRouter, Query, Request, Response
from fastapi.responses import JSONResponse, PlainTextResponse
from pydantic import BaseModel, ConfigDict, Field

from anchoring.errors import AnchorNotFoundError, InvalidAnchorError, StoreUnavailableError
from anchoring.grounding.size import ground_size
from anchoring.model import (
    COLOR_HIST_BINS,
    FSUM_SHAPE,
    Anchor,
    ColorName,
    Observation,
    SizeName,
    normalize_category,
)
from server.runtime import Runtime
from server.services.anchoring import DEFAULT_LIMIT, MAX_LIMIT, anchor_stats, make_query
from server.wire import anchor_detail

router = APIRouter()

_HIST_SIZE = int(np.prod(COLOR_HIST_BINS))
_FSUM_SIZE = int(np.prod(FSUM_SHAPE))


class PointIn(BaseModel):
    x: float
    y: float
    z: float


class AnchorIn(BaseModel):
    """A new anchor: its symbolic description and whatever attributes the caller has."""

    model_config = ConfigDict(populate_by_name=True, extra="forbid")

    category: str = Field(alias="class", min_length=1, max_length=100, examples=["coffee_mug"])
    synset: str | None = Field(default=None, max_length=100, examples=["coffee_mug.n.01"])
    color: ColorName | None = None
    size: SizeName | None = None
    location: str = Field(default="", max_length=100, examples=["kitchen_table"])
    room: str = Field(default="", max_length=100, examples=["kitchen"])
    position: PointIn = PointIn(x=0.0, y=0.0, z=0.0)
    extent: PointIn | None = None
    probability: float = Field(default=1.0, ge=0.0, le=1.0)
    color_histogram: list[float] | None = Field(
        default=None, description=f"{_HIST_SIZE} values: HSV 16x4x4, summing to 1"
    )
    fsum: list[float] | None = Field(default=None, description=f"{_FSUM_SIZE} values in [0, 1]")
    symbol: str | None = Field(
        default=None, description="an explicit symbol; by default one is allocated (class-N)"
    )
    extra: dict[str, Any] = Field(default_factory=dict)


def _runtime(request: Request) -> Runtime:
    runtime: Runtime = request.app.state.runtime
    return runtime


def _array(values: list[float] | None, shape: tuple[int, ...], name: str) -> Any:
    if values is None:
        return None
    if len(values) != int(np.prod(shape)):
        raise InvalidAnchorError(f"{name} must have {int(np.prod(shape))} values")
    return np.asarray(values, dtype=np.float32).reshape(shape)


@router.get("/anchors", tags=["anchors"])
async def list_anchors(
    request: Request,
    *,
    class_: Annotated[str | None, Query(alias="class")] = None,
    synset: str | None = None,
    color: str | None = None,
    size: str | None = None,
    location: str | None = None,
    room: str | None = None,
    state: str | None = None,
    hypernym: str | None = None,
    limit: Annotated[int, Query(ge=1, le=MAX_LIMIT)] = DEFAULT_LIMIT,
    offset: Annotated[int, Query(ge=0)] = 0,
) -> dict[str, Any]:
    """Anchors matching every given filter, most recently seen first."""
    store = _runtime(request).store
    filters = {
        "class": class_, "synset": synset, "color": color, "size": size,
        "location": location, "room": room, "state": state, "hypernym": hypernym,
    }  # fmt: skip
    query = make_query(filters, limit=limit, offset=offset)
    summaries = _runtime(request).summaries
    anchors, total = store.index.search(query)
    return {
        "total": total,
        "offset": offset,
        "limit": limit,
        "anchors": [summaries.get(a) for a in anchors],
    }


@router.get("/anchors/{symbol}", tags=["anchors"])
async def get_anchor(
    request: Request,
    symbol: str,
    history_limit: Annotated[int | None, Query(ge=0)] = None,
    attributes: bool = False,
) -> dict[str, Any]:
    """One anchor with its history (old symbols of merged anchors resolve to the keeper)."""
    anchor = _runtime(request).store.index.get(symbol)
    if anchor is None:
        raise AnchorNotFoundError(symbol)
    return anchor_detail(anchor, history_limit=history_limit, attributes=attributes)


@router.post("/anchors", status_code=201, tags=["anchors"])
async def create_anchor(request: Request, body: AnchorIn, response: Response) -> dict[str, Any]:
    """Create an anchor from a symbolic description and attributes."""
    runtime = _runtime(request)
    store = runtime.store
    category = normalize_category(body.category)
    synset = body.synset or runtime.synset_of(category)
    if synset is None:
        raise InvalidAnchorError(
            f"class {category!r} is new to the anchor space: give its WordNet synset"
        )
    extent = (body.extent.x, body.extent.y, body.extent.z) if body.extent else None
    size = body.size.value if body.size else None
    if size is None:
        if extent is None:
            raise InvalidAnchorError("give size or extent")
        volume = extent[0] * extent[1] * extent[2]
        size = ground_size(volume, store.index.volume_statistics()).value
    histogram = _array(body.color_histogram, COLOR_HIST_BINS, "color_histogram")
    color = body.color.value if body.color else runtime.color_of(histogram)
    if color is None:
        raise InvalidAnchorError("give color or color_histogram")
    if body.symbol:
        symbol = body.symbol
        store.note_external_symbols([symbol])
    else:
        symbol = await store.allocate_symbol(category)
    now = time.time()
    position = (body.position.x, body.position.y, body.position.z)
    location = normalize_category(body.location) if body.location else ""
    anchor = Anchor(
        symbol=symbol,
        category=category,
        synset=synset,
        color=color,
        size=size,
        created=now,
        last_seen=now,
        position=position,
        extent=extent or (0.0, 0.0, 0.0),
        location=location,
        room=normalize_category(body.room) if body.room else "",
        class_probability=body.probability,
        color_histogram=histogram,
        fsum=_array(body.fsum, FSUM_SHAPE, "fsum"),
        history=(Observation(now, position, extent=extent, location=location),),
        extra=body.extra,
    )
    # Annotated before it is written (hypernym paths), so no follow-up update is needed.
    (anchor,) = await runtime.annotate([anchor])
    await store.create(anchor)
    response.headers["Location"] = f"/anchors/{symbol}"
    return anchor_detail(anchor)


@router.delete("/anchors/{symbol}", tags=["anchors"])
async def delete_anchor(request: Request, symbol: str) -> dict[str, Any]:
    """Delete an anchor; its symbol is never reused."""
    anchor = await _runtime(request).store.delete(symbol)
    return {"deleted": anchor.symbol}


class MergeIn(BaseModel):
    """The anchors to merge into the one of the path."""

    model_config = ConfigDict(extra="forbid")

    absorbed: list[str] = Field(min_length=1, max_length=100, examples=[["cup-7"]])


@router.post("/anchors/{symbol}/merge", tags=["anchors"])
async def merge_anchors(request: Request, symbol: str, body: MergeIn) -> dict[str, Any]:
    """Merge other anchors into this one (as ``/anchoring/merge``): their symbols become
    aliases of it; it keeps its attributes; histories are interleaved by time."""
    merged = await _runtime(request).store.merge(symbol, body.absorbed)
    return anchor_detail(merged)


@router.get("/stats", tags=["anchors"])
async def stats(request: Request) -> dict[str, Any]:
    """Counts over the anchor space (as ``/anchoring/stats``)."""
    return anchor_stats(_runtime(request).store)


@router.get("/health", tags=["operations"])
async def health(request: Request) -> JSONResponse:
    """200 when the database answers and every component is ready (or degraded, such as
    the semantic layer without a WordNet corpus: ``status: degraded``); 503 when the
    database does not answer or a component is still loading."""
    runtime = _runtime(request)
    body: dict[str, Any] = {
        "status": "ok",
        "anchors": len(runtime.store.index),
        "connections": runtime.hub.connections,
    }
    code = 200
    for name, state_of in runtime.health.items():
        state = state_of()
        body[name] = state
        if state == "loading":
            body["status"], code = "starting", 503
        elif state != "ready" and code == 200:
            body["status"] = "degraded"
    try:
        body["database_latency_ms"] = round(await runtime.store.ping() * 1000, 2)
        body["database"] = "ok"
    except StoreUnavailableError:
        body.update(status="degraded", database="unavailable")
        code = 503
    return JSONResponse(body, status_code=code)


@router.get("/metrics", tags=["operations"], response_class=PlainTextResponse)
async def metrics(request: Request) -> PlainTextResponse:
    """Prometheus text exposition."""
    text = _runtime(request).metrics.render()
    return PlainTextResponse(text, media_type="text/plain; version=0.0.4; charset=utf-8")

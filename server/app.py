"""The FastAPI application: rosbridge WebSocket at ``/``, REST and OpenAPI docs beside it.

``create_app`` wires the parts; the lifespan opens the store (waiting for the database
while it starts), seeds a simulated grocery anchor space into an empty database, and
closes everything at shutdown.
"""

from __future__ import annotations

import asyncio
import gc
import logging
import time
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Any

from fastapi import FastAPI
from fastapi.responses import FileResponse, RedirectResponse
from fastapi.staticfiles import StaticFiles
from tqdm import tqdm

from anchoring.errors import StoreUnavailableError
from anchoring.sim.grocery import generate_anchors
from anchoring.store import AnchorStore, StoreConfig
from anchoring.store.supervisor import SupervisorStats
from server.errors import install_handlers, wire_text
from server.feed import AnchorFeed
from server.metrics import Metrics
from server.rest import router as rest_router
from server.rosbridge.hub import Hub
from server.runtime import Runtime
from server.services.anchoring import AnchoringServices
from server.services.semantic import router as semantic_router
from server.settings import Settings
from server.wire import SummaryCache
from server.ws import rosbridge_endpoint

log = logging.getLogger(__name__)
WEB_DIR = Path(__file__).resolve().parent / "web"

Plugin = Callable[[Runtime], Any]
"""Called with the runtime after the store is open (and before serving); may return an
awaitable. The semantic layer attaches itself this way."""


async def open_store(store: AnchorStore, wait_s: float) -> None:
    """Open the store, retrying while the database is not up yet (containers start together).

    Raises:
        StoreUnavailableError: the database did not answer within ``wait_s``.
    """
    deadline = time.monotonic() + wait_s
    while True:
        try:
            await store.open()
            return
        except StoreUnavailableError:
            await store.close()
            if time.monotonic() > deadline:
                raise
            log.warning("waiting for the anchor database at %s", store.config.uri)
            await asyncio.sleep(1.0)


async def seed_if_empty(runtime: Runtime, settings: Settings) -> int:
    """Import the simulated grocery space into an empty anchor space; return anchors added.

    The plugins annotate the anchors first (hypernym paths), so nothing is rewritten later.
    """
    store = runtime.store
    if settings.seed_anchors <= 0 or len(store.index) > 0:
        return 0
    anchors = await runtime.annotate(generate_anchors(settings.seed_anchors, seed=settings.seed))
    with tqdm(total=len(anchors), desc="seeding anchor space", unit="anchor") as bar:
        added = await store.import_anchors(anchors, notify=False, progress=bar.update)
    log.info("seeded %d simulated grocery anchors (seed %d)", added, settings.seed)
    return added


def create_app(
    settings: Settings,
    *,
    mongodb_uri: str,
    plugins: list[Plugin] | None = None,
    startup_wait_s: float = 60.0,
    database_stats: SupervisorStats | None = None,
) -> FastAPI:
    """The server application for the MongoDB at ``mongodb_uri`` (``database_stats``: the
    counters of the embedded database's supervisor, for ``/metrics``)."""
    store = AnchorStore(
        StoreConfig(
            mongodb_uri,
            database=settings.database,
            timeout_s=settings.db_timeout_s,
            history_limit=settings.history_limit,
            follow_poll_s=settings.follow_poll_ms / 1000,
            retention_s=settings.log_retention_s,
        )
    )
    hub = Hub(settings.rosbridge_config(), error_mapper=wire_text)
    summaries = SummaryCache()
    runtime = Runtime(
        store=store, hub=hub, summaries=summaries, metrics=Metrics(hub, store, database_stats)
    )
    AnchoringServices(store, summaries, runtime.lemmas_of).register(hub)
    AnchorFeed(hub, summaries).attach(store)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        await open_store(store, startup_wait_s)
        for plugin in plugins or ():
            result = plugin(runtime)
            if asyncio.iscoroutine(result):
                await result
        await seed_if_empty(runtime, settings)
        log.info("anchor space %r: %d anchors", settings.database, len(store.index))
        for hook in runtime.ready_hooks:
            await hook()
        # The working set and the ontology are long-lived: keep the cyclic garbage
        # collector from rescanning them on every full collection while serving.
        gc.collect()
        gc.freeze()
        try:
            yield
        finally:
            hub.close()
            for close in reversed(runtime.closers):
                await close()
            await store.close()

    app = FastAPI(
        title="Semantic anchor server",
        summary="Perceptual anchoring in MongoDB, served over rosbridge v2",
        version="0.1.0",
        lifespan=lifespan,
    )
    app.state.runtime = runtime
    app.state.settings = settings
    install_handlers(app)
    app.add_api_websocket_route("/", rosbridge_endpoint(hub))
    app.mount("/ui/static", StaticFiles(directory=WEB_DIR), name="ui-static")

    @app.get("/", include_in_schema=False)
    async def root() -> RedirectResponse:
        # A browser opening the rosbridge URL gets the web page.
        return RedirectResponse("/ui")

    @app.get("/ui", include_in_schema=False)
    async def ui() -> FileResponse:
        return FileResponse(WEB_DIR / "index.html")

    app.include_router(rest_router)
    app.include_router(semantic_router)
    return app

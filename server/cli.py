"""``anchor-server``: run the semantic anchor server.

``anchor-server run`` starts the embedded FerretDB unless ``MONGODB_URI`` is set, seeds a
simulated grocery anchor space into an empty database, and serves the rosbridge WebSocket
at ``ws://HOST:9090/`` with REST and OpenAPI docs (``/docs``) on the same port.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import sys
from collections.abc import Iterator
from dataclasses import replace

import uvicorn

from anchoring.errors import DatabaseServerError
from anchoring.store.embedded import EmbeddedFerretDB, var_dir
from anchoring.store.supervisor import Supervisor, SupervisorStats
from server.app import create_app
from server.plugins import default_plugins
from server.settings import Settings, SettingsError

log = logging.getLogger("server")


@contextlib.contextmanager
def database(settings: Settings) -> Iterator[tuple[str, SupervisorStats | None]]:
    """Yield the MongoDB URI to use, starting the embedded FerretDB (and its supervisor, which
    restarts it if it dies) if none is configured; and the supervisor's counters."""
    if settings.mongodb_uri:
        yield settings.mongodb_uri, None
        return
    data_dir = var_dir() / "ferretdb" / "data"
    server = EmbeddedFerretDB(
        data_dir, port=settings.db_port, log_path=var_dir() / "log" / "ferretdb.log"
    )
    print(
        f"starting the embedded FerretDB on port {settings.db_port} (data in {data_dir})",
        file=sys.stderr,
    )
    with server, Supervisor(server) as supervisor:
        yield server.uri, supervisor.stats


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="anchor-server", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="serve (see the module docs for the environment variables)")
    run.add_argument("--host")
    run.add_argument("--port", type=int)
    run.add_argument("--no-seed", action="store_true", help="do not seed an empty database")
    args = parser.parse_args(argv)

    try:
        settings = Settings.from_env()
    except SettingsError as exc:
        print(f"anchor-server: {exc}", file=sys.stderr)
        return 2
    settings = replace(
        settings,
        host=args.host or settings.host,
        port=args.port or settings.port,
        seed_anchors=0 if args.no_seed else settings.seed_anchors,
    )
    logging.basicConfig(
        level=settings.log_level.upper(), format="%(asctime)s %(levelname)s %(name)s: %(message)s"
    )
    os.environ.setdefault("NLTK_DATA", str(var_dir() / "nltk_data"))
    try:
        with database(settings) as (uri, supervised):
            app = create_app(
                settings, mongodb_uri=uri, plugins=default_plugins(), database_stats=supervised
            )
            uvicorn.run(
                app,
                host=settings.host,
                port=settings.port,
                log_level=settings.log_level,
                # Above the rosbridge limit, so an oversize message gets the documented
                # error reply rather than a close from the WebSocket layer.
                ws_max_size=settings.max_message_size * 2,
                ws_ping_interval=20.0,
                ws_ping_timeout=20.0,
            )
    except DatabaseServerError as exc:
        print(f"anchor-server: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

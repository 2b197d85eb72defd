"""WebSocket load generator for rosbridge servers, with a bare-endpoint ceiling.

N clients, each doing call -> wait for the reply -> call, run in separate worker processes
(``websockets`` asyncio clients) so that the load generator does not share the server's
event loop. Reported: calls/s, p50, p99 and mean latency of the measured window (after a
warm-up).

As a library (other benchmarks import it)::

    from bench.wsload import run_load, start_server
    with start_server("bare", reply_size=2000) as bare:
        ceiling = run_load(bare.url, {"op": "call_service", "service": "/x"}, clients=10)
    result = run_load("ws://127.0.0.1:9090/", find_request, clients=10, duration=5)

As a CLI::

    python -m bench.wsload                        # bare vs rosbridge core, 1 and 10 clients
    python -m bench.wsload --ws auto,websockets --apps bare,core,core-sync --repeat 5
    python -m bench.wsload load --url ws://127.0.0.1:9090/ \
        --request '{"op":"call_service","service":"/anchoring/find","args":{"class":"cup"}}'

``python -m bench.wsload serve --app core --port P`` serves one of the test apps: ``bare``
(a FastAPI WebSocket answering every frame with a fixed reply of ``--reply-size`` bytes),
``core`` (the rosbridge core with an ``async def`` built-in service ``/bench/fixed`` whose
response has about that size) or ``core-sync`` (the same service as a plain function).

The machine is shared and calls/s are noisy: ``compare`` interleaves the runs, repeats them
and reports medians, and also the server's CPU time per call (from ``/proc``), which other
load on the machine disturbs much less.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import multiprocessing as mp
import os
import platform
import socket
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import orjson
from fastapi import FastAPI, WebSocket, WebSocketDisconnect

RequestFactory = Callable[[int, int], Mapping[str, Any]]
"""(client index, call number) -> request; must be a module-level function (pickled)."""

BENCH_SERVICE = "/bench/fixed"
DEFAULT_REQUEST: Mapping[str, Any] = {
    "op": "call_service",
    "service": BENCH_SERVICE,
    "args": {"class": "cup", "color": "red", "limit": 10},
}
# uvicorn's choices; "auto" (uvicorn's default, what the anchor server runs with) is
# websockets-sansio when websockets is installed.
WS_IMPLEMENTATIONS = ("auto", "websockets-sansio", "websockets", "wsproto")


@dataclass(frozen=True, slots=True)
class LoadResult:
    """The outcome of one load run (latencies in milliseconds)."""

    url: str
    clients: int
    duration: float
    calls: int
    errors: int
    calls_per_s: float
    p50_ms: float
    p99_ms: float
    mean_ms: float
    server_cpu_us: float | None = None  # server CPU time per call, if its pid was given

    def row(self, label: str) -> str:
        cpu = "" if self.server_cpu_us is None else f"{self.server_cpu_us:.0f}"
        return (
            f"| {label} | {self.clients} | {self.calls_per_s:,.0f} | {self.p50_ms:.2f} | "
            f"{self.p99_ms:.2f} | {cpu} | {self.errors} |"
        )


# -- the load generator -------------------------------------------------------------------


def _frame_maker(request: Mapping[str, Any] | RequestFactory) -> Callable[[int, int], str]:
    if callable(request):
        factory = request

        def make(client: int, n: int) -> str:
            message = dict(factory(client, n))
            message.setdefault("id", f"c{client}:{n}")
            return orjson.dumps(message).decode()

        return make
    body = orjson.dumps({k: v for k, v in request.items() if k != "id"}).decode()
    rest = body[1:]  # without "{"
    sep = "," if rest != "}" else ""

    def make_fixed(client: int, n: int) -> str:
        return f'{{"id":"c{client}:{n}"{sep}{rest}'

    return make_fixed


async def _client(
    url: str,
    index: int,
    *,
    make: Callable[[int, int], str],
    start_at: float,
    record_from: float,
    stop_at: float,
    latencies: list[float],
    errors: list[int],
) -> None:
    from websockets.asyncio.client import connect

    async with connect(url, compression=None, max_size=None, ping_interval=None) as ws:
        await asyncio.sleep(max(0.0, start_at - time.monotonic()))
        n = 0
        now = time.monotonic()
        while now < stop_at:
            frame = make(index, n)
            t0 = time.perf_counter()
            await ws.send(frame)
            reply = await ws.recv()
            t1 = time.perf_counter()
            n += 1
            now = time.monotonic()
            if now >= record_from and now < stop_at:
                latencies.append(t1 - t0)
                if '"result":true' not in str(reply):
                    errors[0] += 1


def _worker(
    url: str,
    request: Mapping[str, Any] | RequestFactory,
    client_ids: Sequence[int],
    *,
    start_at: float,
    warmup: float,
    duration: float,
    out: Any,
) -> None:
    make = _frame_maker(request)
    latencies: list[float] = []
    errors = [0]

    async def main() -> None:
        record_from = start_at + warmup
        stop_at = record_from + duration
        await asyncio.gather(
            *(
                _client(
                    url,
                    i,
                    make=make,
                    start_at=start_at,
                    record_from=record_from,
                    stop_at=stop_at,
                    latencies=latencies,
                    errors=errors,
                )
                for i in client_ids
            )
        )

    try:
        import uvloop

        uvloop.run(main())
    except ImportError:
        asyncio.run(main())
    out.send((latencies, errors[0]))
    out.close()


def run_load(
    url: str,
    request: Mapping[str, Any] | RequestFactory = DEFAULT_REQUEST,
    *,
    clients: int = 10,
    duration: float = 5.0,
    warmup: float = 1.0,
    processes: int = 1,
    progress: bool = False,
    server_pid: int | None = None,
    start_delay: float | None = None,
) -> LoadResult:
    """Run ``clients`` concurrent call->reply->call loops against ``url``.

    ``request`` is a JSON object sent as one text frame (an ``id`` is added per call) or a
    module-level factory ``(client, n) -> request``. A reply counts as an error unless it
    contains ``"result":true``. Clients are spread over ``processes`` worker processes.
    With ``server_pid``, the server's CPU time during the measured window is sampled
    (``server_cpu_us`` per call): less sensitive to other load on the machine than calls/s.
    ``start_delay`` is the time the workers get to start and connect before the clients
    begin (default 1 s + 0.5 s per process); a worker that is not ready by then sends
    nothing in the window, so give a loaded machine more.
    Workers are spawned processes: call this from a module or under
    ``if __name__ == "__main__":``.

    Raises:
        RuntimeError: a worker process failed (for example the server refused the
            connection).
    """
    ctx = mp.get_context("spawn")
    processes = max(1, min(processes, clients))
    groups = [list(range(p, clients, processes)) for p in range(processes)]
    # Time for spawn + connect (a spawned worker imports the caller's main module first).
    delay = 1.0 + 0.5 * processes if start_delay is None else start_delay
    start_at = time.monotonic() + delay
    workers = []
    for group in groups:
        receiver, sender = ctx.Pipe(duplex=False)
        proc = ctx.Process(
            target=_worker,
            args=(url, request, group),
            kwargs={
                "start_at": start_at,
                "warmup": warmup,
                "duration": duration,
                "out": sender,
            },
        )
        proc.start()
        sender.close()
        workers.append((proc, receiver))
    cpu_start = None
    if server_pid is not None:
        _wait_with_progress(start_at + warmup, progress, f"{clients} clients warm-up")
        cpu_start = _cpu_seconds(server_pid)
    _wait_with_progress(start_at + warmup + duration, progress, f"{clients} clients")
    cpu_used = None if cpu_start is None else _cpu_seconds(server_pid or 0) - cpu_start
    latencies: list[float] = []
    errors = 0
    for proc, receiver in workers:
        try:
            part, part_errors = receiver.recv()
        except EOFError:
            proc.join()
            raise RuntimeError(f"load worker failed (exit code {proc.exitcode})") from None
        proc.join()
        latencies.extend(part)
        errors += part_errors
    if not latencies:
        raise RuntimeError("no calls completed")
    latencies.sort()
    ms = [x * 1000.0 for x in latencies]
    return LoadResult(
        url=url,
        clients=clients,
        duration=duration,
        calls=len(ms),
        errors=errors,
        calls_per_s=len(ms) / duration,
        p50_ms=_percentile(ms, 50),
        p99_ms=_percentile(ms, 99),
        mean_ms=statistics.fmean(ms),
        server_cpu_us=None if cpu_used is None else cpu_used / len(ms) * 1e6,
    )


def _cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of a process, from ``/proc/PID/stat`` (Linux)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    # fields[0] is the state (field 3 of proc(5)); utime and stime are fields 14 and 15
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _percentile(sorted_values: Sequence[float], pct: float) -> float:
    index = min(len(sorted_values) - 1, max(0, round(pct / 100 * (len(sorted_values) - 1))))
    return sorted_values[index]


def _wait_with_progress(until: float, progress: bool, label: str) -> None:
    if not progress:
        time.sleep(max(0.0, until - time.monotonic()))
        return
    from tqdm import tqdm

    total = max(0.0, until - time.monotonic())
    with tqdm(total=round(total, 1), desc=label, unit="s", leave=False) as bar:
        while (left := until - time.monotonic()) > 0:
            time.sleep(min(0.25, left))
            bar.n = round(total - max(0.0, until - time.monotonic()), 1)
            bar.refresh()


def measure_reply(url: str, request: Mapping[str, Any] = DEFAULT_REQUEST) -> str:
    """Send one request and return the reply text (to size a bare endpoint's reply)."""
    from websockets.sync.client import connect

    with connect(url, compression=None, max_size=None) as ws:
        ws.send(_frame_maker(request)(0, 0))
        return str(ws.recv())


# -- the servers under test ---------------------------------------------------------------


def fixed_reply(size: int) -> str:
    """A successful service_response JSON text of exactly ``size`` characters (>= 80)."""
    head = '{"op":"service_response","id":"c0:0","service":"/bench/fixed","values":{"pad":"'
    tail = '"},"result":true}'
    return head + "x" * max(0, size - len(head) - len(tail)) + tail


def fixed_values(size: int) -> dict[str, Any]:
    """``values`` for which the core's full service_response has about ``size`` bytes."""
    overhead = len(fixed_reply(0))
    return {"pad": "x" * max(0, size - overhead)}


def bare_app(reply_size: int) -> Any:
    """The ceiling: a FastAPI WebSocket answering each frame with a fixed reply."""
    app = FastAPI()
    reply = fixed_reply(reply_size)

    @app.websocket("/")
    async def bare(websocket: WebSocket) -> None:
        await websocket.accept()
        try:
            while True:
                await websocket.receive_text()
                await websocket.send_text(reply)
        except WebSocketDisconnect:
            pass

    return app


def core_app(reply_size: int, *, sync: bool = False) -> Any:
    """The rosbridge core with a trivial built-in service ``/bench/fixed``.

    ``sync``: register it as a plain function (answered inline) instead of ``async def``.
    """
    from server.rosbridge import Hub
    from server.ws import rosbridge_endpoint

    hub = Hub()
    values = fixed_values(reply_size)

    async def fixed(args: Mapping[str, Any]) -> Mapping[str, Any]:
        return values

    def fixed_sync(args: Mapping[str, Any]) -> Mapping[str, Any]:
        return values

    hub.register_service(BENCH_SERVICE, "bench/Fixed", fixed_sync if sync else fixed)
    app = FastAPI()
    app.add_api_websocket_route("/", rosbridge_endpoint(hub))
    return app


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass(frozen=True, slots=True)
class ServerProcess:
    url: str
    process: subprocess.Popen[bytes]


@contextlib.contextmanager
def start_server(
    app: str,
    *,
    reply_size: int = 2000,
    ws: str = "auto",
    port: int | None = None,
) -> Iterator[ServerProcess]:
    """Serve ``bare`` or ``core`` in a uvicorn subprocess (uvloop, httptools, ``ws``)."""
    port = port or free_port()
    cmd = [
        sys.executable, "-m", "bench.wsload", "serve",
        "--app", app, "--port", str(port), "--ws", ws, "--reply-size", str(reply_size),
    ]  # fmt: skip
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    proc = subprocess.Popen(cmd, cwd=root)
    try:
        _wait_port(port, proc)
        yield ServerProcess(url=f"ws://127.0.0.1:{port}/", process=proc)
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _wait_port(port: int, proc: subprocess.Popen[bytes], timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"server exited with code {proc.returncode}")
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.05)
    raise RuntimeError(f"server did not listen on port {port} within {timeout} s")


def serve(app: str, port: int, ws: str, reply_size: int) -> None:
    import uvicorn

    factories: dict[str, Callable[[int], Any]] = {
        "bare": bare_app,
        "core": core_app,
        "core-sync": lambda size: core_app(size, sync=True),
    }
    uvicorn.run(
        factories[app](reply_size),
        host="127.0.0.1",
        port=port,
        loop="uvloop",
        http="httptools",
        ws=ws,
        ws_per_message_deflate=False,
        log_level="warning",
        lifespan="off",
    )


# -- CLI ----------------------------------------------------------------------------------


def median_result(results: Sequence[LoadResult]) -> LoadResult:
    """The median of repeated runs, field by field."""
    first = results[0]
    return LoadResult(
        url=first.url,
        clients=first.clients,
        duration=first.duration,
        calls=round(statistics.median(r.calls for r in results)),
        errors=sum(r.errors for r in results),
        calls_per_s=statistics.median(r.calls_per_s for r in results),
        server_cpu_us=(
            None
            if any(r.server_cpu_us is None for r in results)
            else statistics.median(r.server_cpu_us or 0.0 for r in results)
        ),
        p50_ms=statistics.median(r.p50_ms for r in results),
        p99_ms=statistics.median(r.p99_ms for r in results),
        mean_ms=statistics.median(r.mean_ms for r in results),
    )


def compare(
    ws_impls: Sequence[str],
    clients: Sequence[int],
    *,
    duration: float,
    reply_size: int,
    apps: Sequence[str] = ("bare", "core"),
    repeat: int = 3,
) -> list[str]:
    """Bare endpoint vs rosbridge core, per ws implementation and client count.

    All servers run at once; runs are interleaved (bare, core, bare, core, ...) and
    repeated, and the medians reported, so that noise from other work on the machine
    hits both sides alike.
    """
    lines = [
        f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}; reply {reply_size} bytes; median of {repeat} "
        f"interleaved runs of {duration:g} s.",
        "",
        "| server | clients | calls/s | p50 ms | p99 ms | server CPU µs/call | errors |",
        "|---|---|---|---|---|---|---|",
    ]
    summary = []
    for ws in ws_impls:
        runs: dict[tuple[str, int], list[LoadResult]] = {}
        with contextlib.ExitStack() as stack:
            servers = {
                app: stack.enter_context(start_server(app, reply_size=reply_size, ws=ws))
                for app in apps
            }
            for app, server in servers.items():
                if app != "bare":
                    size = len(measure_reply(server.url))
                    print(f"{app} reply: {size} bytes", file=sys.stderr)
            for n in clients:
                for rep in range(repeat):
                    for app, server in servers.items():
                        result = run_load(
                            server.url,
                            clients=n,
                            duration=duration,
                            progress=True,
                            server_pid=server.process.pid,
                        )
                        runs.setdefault((app, n), []).append(result)
                        print(f"run {rep + 1}/{repeat}: {result.row(f'{app} ({ws})')}",
                              file=sys.stderr)  # fmt: skip
        results = {key: median_result(value) for key, value in runs.items()}
        for n in clients:
            for app in apps:
                lines.append(results[(app, n)].row(f"{app} ({ws})"))
        for app in apps:
            if app == "bare" or "bare" not in apps:
                continue
            for n in clients:
                core, bare = results[(app, n)], results[("bare", n)]
                ratio = core.calls_per_s / bare.calls_per_s
                line = f"* {ws}, {n} clients: {app} / bare = {ratio:.0%} of the calls/s"
                if core.server_cpu_us and bare.server_cpu_us:
                    line += (
                        f"; server CPU per call {core.server_cpu_us:.0f} µs vs "
                        f"{bare.server_cpu_us:.0f} µs (bare/core = "
                        f"{bare.server_cpu_us / core.server_cpu_us:.0%})"
                    )
                summary.append(line)
    return [*lines, "", *summary]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m bench.wsload", description=__doc__.split("\n")[0]
    )
    sub = parser.add_subparsers(dest="command")
    parser.add_argument("--ws", default="auto", help="uvicorn ws implementations, comma-separated")
    parser.add_argument("--clients", default="1,10")
    parser.add_argument("--duration", type=float, default=5.0)
    parser.add_argument("--reply-size", type=int, default=2000)
    parser.add_argument("--apps", default="bare,core", help="of bare, core, core-sync")
    parser.add_argument("--repeat", type=int, default=3, help="interleaved runs per setting")

    p_serve = sub.add_parser("serve", help="serve a test app (used by start_server)")
    p_serve.add_argument("--app", choices=("bare", "core", "core-sync"), required=True)
    p_serve.add_argument("--port", type=int, required=True)
    p_serve.add_argument("--ws", default="auto")
    p_serve.add_argument("--reply-size", type=int, default=2000)

    p_load = sub.add_parser("load", help="load an existing server")
    p_load.add_argument("--url", required=True)
    p_load.add_argument("--request", default=orjson.dumps(DEFAULT_REQUEST).decode())
    p_load.add_argument("--clients", default="1,10")
    p_load.add_argument("--duration", type=float, default=5.0)
    p_load.add_argument("--processes", type=int, default=1)
    args = parser.parse_args(argv)

    if args.command == "serve":
        serve(args.app, args.port, args.ws, args.reply_size)
        return 0
    if args.command == "load":
        request = orjson.loads(args.request)
        print("| server | clients | calls/s | p50 ms | p99 ms | server CPU µs/call | errors |")
        print("|---|---|---|---|---|---|---|")
        for n in (int(c) for c in args.clients.split(",")):
            result = run_load(
                args.url, request, clients=n, duration=args.duration,
                processes=args.processes, progress=True,
            )  # fmt: skip
            print(result.row(args.url))
        return 0
    clients = [int(c) for c in args.clients.split(",")]
    ws_impls = [w for w in args.ws.split(",") if w]
    apps = [a for a in args.apps.split(",") if a]
    print(
        "\n".join(
            compare(
                ws_impls,
                clients,
                duration=args.duration,
                reply_size=args.reply_size,
                apps=apps,
                repeat=args.repeat,
            )
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Several processes on one database: database writes per frame, and how soon a commit is
seen by the other processes (issue 10).

``python -m bench.followers [--frames 300] [--before REV] [--repeat 3] [--backend both]``

1. **Writes per frame.** A stream of frames (10 objects re-perceived with noise; every 10th
   frame one new object) is anchored by an :class:`AnchorManager` on an
   :class:`AnchorStore` with the semantic layer attached, as in the server. Every command the
   driver sends is counted (pymongo command monitoring). With ``--before REV`` the same
   stream also runs on the code of revision ``REV`` (a ``git worktree`` under ``var/``), in
   the same run, on a fresh database of the same FerretDB.
2. **Visibility delay.** One writer process commits frames at ~30 a second; two follower
   processes record, for every commit, the time from the commit to their listener hearing
   it (same machine, same clock). Reported: p50 / p99 / max per follower.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CATEGORIES = [
    ("coffee_mug", "coffee_mug.n.01"),
    ("apple", "apple.n.01"),
    ("banana", "banana.n.02"),
    ("orange", "orange.n.01"),
    ("water_bottle", "water_bottle.n.01"),
    ("lemon", "lemon.n.01"),
]


def percept(i: int, rng: np.random.Generator) -> Any:
    from anchoring.model import COLOR_HIST_BINS, FSUM_SHAPE
    from anchoring.perception.percept import Classification, PerceptAttributes

    category, synset = CATEGORIES[i % len(CATEGORIES)]
    hist = np.full(COLOR_HIST_BINS, 1e-4, np.float32)
    hist[(3 * i) % 16, 3, 3] = 1.0
    hist /= hist.sum()
    position = (0.3 * (i % 10) + rng.normal(0, 0.003), 0.4 * (i // 10), 0.8)
    cls = Classification(category, synset, 0.9)
    return PerceptAttributes(
        position,
        (0.08, 0.08, 0.1),
        hist,
        np.full(FSUM_SHAPE, 0.3, np.float32),
        category,
        synset,
        0.9,
        (cls,),
        None,
        None,
        "table",
    )


async def count_writes(uri: str, database: str, frames: int) -> dict[str, float]:
    """Anchor the frame stream; return commands and documents written per frame."""
    from pymongo import monitoring

    from anchoring.management import AnchorManager
    from anchoring.store import AnchorStore, StoreConfig
    from semantic.layer import SemanticLayer

    counts: Counter[str] = Counter()
    docs: Counter[str] = Counter()

    class Listener(monitoring.CommandListener):
        def started(self, event: monitoring.CommandStartedEvent) -> None:
            name = event.command_name
            if name in ("insert", "update", "delete", "findAndModify"):
                counts[name] += 1
                key = {"insert": "documents", "update": "updates", "delete": "deletes"}.get(name)
                docs[name] += len(event.command.get(key, ())) if key else 1

        def succeeded(self, event: monitoring.CommandSucceededEvent) -> None:
            pass

        def failed(self, event: monitoring.CommandFailedEvent) -> None:
            pass

    monitoring.register(Listener())
    rng = np.random.default_rng(0)
    # A long timeout: the revision before the log (--before) scans FerretDB for seconds.
    async with AnchorStore(StoreConfig(uri, database=database, timeout_s=60.0)) as store:
        layer = SemanticLayer(store)
        await layer.start()
        manager = AnchorManager(store)
        objects = 10
        t = 1_700_000_000.0
        await manager.process([percept(i, rng) for i in range(objects)], t)
        await layer.flush()
        counts.clear()
        docs.clear()
        for frame in range(frames):
            if frame % 10 == 9:
                objects += 1
            t += 0.1
            await manager.process([percept(i, rng) for i in range(objects)], t)
        await layer.flush()
        await layer.close()
    return {
        "commands": sum(counts.values()) / frames,
        "documents": sum(docs.values()) / frames,
        "new_per_frame": 0.1,
    }


async def writer(uri: str, database: str, frames: int) -> None:
    from anchoring.management import AnchorManager
    from anchoring.store import AnchorStore, StoreConfig

    rng = np.random.default_rng(1)
    committed: dict[str, float] = {}

    def heard(changes: Any) -> None:
        # The writer's own listener runs when the commit is acknowledged: the start of the
        # delay a follower sees (the frame stamp would add the writer's processing time).
        committed.setdefault(str(store.revision), time.time())

    async with AnchorStore(StoreConfig(uri, database=database, origin="writer")) as store:
        store.add_listener(heard)
        manager = AnchorManager(store)
        print(json.dumps({"ready": store.revision}), flush=True)
        sys.stdin.readline()
        late = 0
        began = time.monotonic()
        for _ in range(frames):
            start = time.monotonic()
            await manager.process([percept(i, rng) for i in range(10)], time.time())
            spare = 1 / 30 - (time.monotonic() - start)
            late += spare < 0
            await asyncio.sleep(max(0.0, spare))
        rate = frames / (time.monotonic() - began)
        done = {"done": store.revision, "committed": committed, "late": late, "rate": rate}
        print(json.dumps(done), flush=True)


async def follower(uri: str, database: str, poll_s: float) -> None:
    from anchoring.store import AnchorStore, StoreConfig

    heard_at: dict[str, float] = {}
    moved = asyncio.Event()

    def heard(changes: Any) -> None:
        heard_at.setdefault(str(store.revision), time.time())  # one time per commit
        moved.set()

    config = StoreConfig(uri, database=database, follow_poll_s=poll_s)
    started = time.perf_counter()
    async with AnchorStore(config) as store:
        store.add_listener(heard)
        opened = time.perf_counter() - started
        print(json.dumps({"ready": store.revision, "open_s": opened}), flush=True)
        head = int(await asyncio.to_thread(sys.stdin.readline))
        while store.revision < head:
            moved.clear()
            await asyncio.wait_for(moved.wait(), timeout=300.0)
        print(json.dumps({"heard": heard_at, "following": store.following}), flush=True)


def spawn(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "bench.followers", *args],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        cwd=ROOT,
    )


def read(process: subprocess.Popen[str]) -> dict[str, Any]:
    assert process.stdout is not None
    message: dict[str, Any] = json.loads(process.stdout.readline())
    return message


def send(process: subprocess.Popen[str], text: str) -> None:
    assert process.stdin is not None
    process.stdin.write(text + "\n")
    process.stdin.flush()


def visibility(uri: str, frames: int, poll_s: float, run: int) -> list[dict[str, float]]:
    """One writer, two followers, on a fresh database; one row per follower."""
    database = f"followers_{os.getpid()}_{run}"
    w = spawn("writer", uri, database, str(frames))
    read(w)
    followers = [spawn("follower", uri, database, str(poll_s)) for _ in range(2)]
    for f in followers:
        read(f)
    send(w, "go")
    done = read(w)
    head, committed = done["done"], done["committed"]
    rows = []
    for f in followers:
        send(f, str(head))
        heard = read(f)["heard"]
        delays = np.array([heard[k] - committed[k] for k in committed if k in heard]) * 1000
        rows.append(
            {
                "late": done["late"],
                "rate": done["rate"],
                "commits": len(delays),
                "p50": float(np.percentile(delays, 50)),
                "p99": float(np.percentile(delays, 99)),
                "max": float(delays.max()),
            }
        )
    for p in (w, *followers):
        p.wait(timeout=60)
    # A process that opens the space now: its cold start (it reads the log that is left).
    late = spawn("follower", uri, database, str(poll_s))
    opened = read(late)
    send(late, str(head))
    read(late)
    late.wait(timeout=60)
    for row in rows:
        row["open_s"] = float(opened["open_s"])
    return rows


def writes_before(rev: str, uri: str, frames: int) -> dict[str, float]:
    """Run the frame stream on the code of ``rev`` (a worktree under var/)."""
    tree = ROOT / "var" / f"worktree-{rev}"
    if not tree.exists():
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), rev], check=True, cwd=ROOT)
    env = {**os.environ, "PYTHONPATH": str(tree)}
    script = (
        "import asyncio, json, sys; sys.path.insert(0, sys.argv[1]); "
        "import importlib.util as u; "
        f"spec = u.spec_from_file_location('fb', {str(Path(__file__))!r}); "
        "m = u.module_from_spec(spec); spec.loader.exec_module(m); "
        "print(json.dumps(asyncio.run(m.count_writes(sys.argv[2], sys.argv[3], int(sys.argv[4])))))"
    )
    out = subprocess.run(
        [sys.executable, "-c", script, str(tree), uri, f"before_{os.getpid()}", str(frames)],
        env=env,
        capture_output=True,
        text=True,
        check=False,
        cwd=tree,
    )
    if out.returncode != 0:
        raise SystemExit(f"the run on {rev} failed:\n{out.stderr[-3000:]}")
    result: dict[str, float] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.followers", description=__doc__)
    parser.add_argument("role", nargs="?", default="bench")
    parser.add_argument("args", nargs="*")
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--before", help="also measure the writes per frame of this revision")
    parser.add_argument("--poll-ms", type=float, default=20.0)
    parser.add_argument("--no-writes", action="store_true", help="measure the delays only")
    parser.add_argument("--repeat", type=int, default=3, help="runs of the delay measurement")
    parser.add_argument(
        "--backend",
        choices=["sqlite", "postgresql", "both"],
        default="both",
        help="FerretDB's backend (postgresql needs Debian's postgresql package)",
    )
    args = parser.parse_args(argv)
    if args.role in ("writer", "follower"):
        logging.basicConfig(level=logging.INFO, format=f"{args.role} %(asctime)s %(message)s")
    if args.role == "writer":
        asyncio.run(writer(args.args[0], args.args[1], int(args.args[2])))
        return 0
    if args.role == "follower":
        asyncio.run(follower(args.args[0], args.args[1], float(args.args[2])))
        return 0

    from bench.report import table

    backends = ["sqlite", "postgresql"] if args.backend == "both" else [args.backend]
    sections = []
    for backend in backends:
        with database(backend) as uri:
            # Delays first: the old revision's fat writes leave the database busy for a while
            # (SQLite checkpoints, PostgreSQL autovacuum), which would slow the first run.
            print(f"[{backend}] measuring visibility delays ...", file=sys.stderr)
            rows = [
                {"run": run + 1, "follower": i + 1, **row}
                for run in range(args.repeat)
                for i, row in enumerate(visibility(uri, args.frames, args.poll_ms / 1000, run))
            ]
            after = before = None
            if not args.no_writes:
                print(f"[{backend}] measuring writes per frame ...", file=sys.stderr)
                after = asyncio.run(count_writes(uri, f"after_{os.getpid()}", args.frames))
                before = writes_before(args.before, uri, args.frames) if args.before else None
        writes: list[list[object]] = []
        if after is not None:
            row: list[object] = [
                "this revision",
                f"{after['commands']:.2f}",
                f"{after['documents']:.2f}",
            ]
            writes.append(row)
        if before is not None:
            writes.insert(
                0,
                [
                    f"before ({args.before})",
                    f"{before['commands']:.2f}",
                    f"{before['documents']:.2f}",
                ],
            )
        section = f"### FerretDB v1.24.2 on {backend}\n\n"
        if writes:
            section += (
                table(["code", "write commands / frame", "documents written / frame"], writes)
                + "\n\n"
            )
        section += table(
            ["run", "writer frames/s", "follower", "commits heard", "p50 ms", "p99 ms", "max ms"],
            [
                [
                    r["run"],
                    f"{r['rate']:.1f}",
                    r["follower"],
                    r["commits"],
                    f"{r['p50']:.1f}",
                    f"{r['p99']:.1f}",
                    f"{r['max']:.1f}",
                ]
                for r in rows
            ],
        )
        p99s = [r["p99"] for r in rows]
        opens = sorted({(r["run"], r["open_s"]) for r in rows})
        section += (
            f"\n\nA process that opens the space after a run ({args.frames} commits written, "
            "compaction as configured) is loaded in "
            + ", ".join(f"{o * 1000:.0f}" for _, o in opens)
            + " ms (one per run; the store's open and log read, not the Python imports)."
        )
        section += (
            f"\n\nMedian over runs and followers: p50 "
            f"{np.median([r['p50'] for r in rows]):.1f} ms, p99 {np.median(p99s):.1f} ms "
            f"(p99 from {min(p99s):.1f} to {max(p99s):.1f} ms). The writer aims at 30 frames/s "
            "and gets what the database allows."
        )
        sections.append(section)
    body = (
        "Writes: frames of 10 re-perceived objects, one new object every 10th frame, "
        "anchored by `AnchorManager` with the semantic layer attached (as in the server); "
        "every insert / update / delete / findAndModify command counted (warm: after one "
        "frame). Delays: from the writer's acknowledged commit (its own listener) to the "
        "listener of another process hearing it, for every commit, same clock (a writer "
        f"process anchoring frames of 10 objects, at most 30 a second, {args.frames} frames; "
        f"2 follower processes polling every {args.poll_ms:.0f} ms: FerretDB has no change "
        f"streams; {args.repeat} runs, each on a fresh database; followers open and loaded "
        "before the first commit, so a follower's cold start is not in it).\n\n"
        + "\n\n".join(sections)
    )
    command = "python -m bench.followers" + (f" --before {args.before}" if args.before else "")
    command += f" --frames {args.frames} --backend {args.backend} --repeat {args.repeat}"
    from bench.report import write_section

    write_section("followers", "Several processes on one database (issue 10)", command, body)
    print(body)
    return 0


@contextlib.contextmanager
def database(backend: str) -> Iterator[str]:
    """A fresh FerretDB on ``backend`` (``$MONGODB_URI`` instead, when it is set)."""
    from anchoring.store.embedded import EmbeddedFerretDB, free_port

    if os.environ.get("MONGODB_URI"):
        yield os.environ["MONGODB_URI"]
        return
    with tempfile.TemporaryDirectory() as tmp:
        pg_url = None
        if backend == "postgresql":
            pg_url = stack_postgres(Path(tmp) / "pg")
        try:
            with EmbeddedFerretDB(Path(tmp), port=free_port(), postgresql_url=pg_url) as db:
                yield db.uri
        finally:
            if pg_url:
                _as_postgres("pg_ctl", "-D", str(Path(tmp) / "pg"), "-m", "fast", "stop")


def _as_postgres(tool: str, *args: str) -> None:
    binary = f"/usr/lib/postgresql/15/bin/{tool}"
    command = [binary, *args]
    if os.geteuid() == 0:  # PostgreSQL refuses to run as root
        command = ["runuser", "-u", "postgres", "--", *command]
    subprocess.run(command, check=True, capture_output=True)


def stack_postgres(data: Path) -> str:
    """Start a throw-away PostgreSQL cluster in ``data``; return FerretDB's URL for it."""
    from anchoring.store.embedded import free_port

    data.mkdir(parents=True)
    if os.geteuid() == 0:
        shutil.chown(data, "postgres")
        shutil.chown(data.parent, "postgres")
    _as_postgres("initdb", "-D", str(data), "-U", "ferret", "--auth=trust")
    port = free_port()
    _as_postgres(
        "pg_ctl",
        "-D",
        str(data),
        "-l",
        str(data / "server.log"),  # else the server keeps pg_ctl's output pipe open
        "-w",
        "-o",
        f"-p {port} -k {data} -c fsync=off",
        "start",
    )
    return f"postgres://ferret@127.0.0.1:{port}/postgres"


if __name__ == "__main__":
    raise SystemExit(main())

"""``anchor-replay``: play a recording into the anchor server and score what it anchored.

::

    anchor-replay FILE [--url ws://127.0.0.1:9090/ | --local [--no-tracker] [--model FILE]]
                  [--speed recorded|max] [--window N] [--json] [--quiet]

Over the wire (default), the recording's frames are published on ``/anchoring/percepts``
of a running server, through the rosbridge WebSocket; what became of each percept is read
back from ``/anchoring/perception/frames`` (a publish has no reply in rosbridge v2). At
``--speed max`` frames go in windows of ``--window`` (default 32, half the server's queue):
the next window waits until the server has dealt with the last one, so none is dropped.
At ``--speed recorded`` frames keep their recorded spacing.

``--local`` anchors the frames in this process instead, as the server does (the shipped
model and the tracker; ``--no-tracker`` without it), in an in-memory anchor space per
``run``: no server needed.

The scores (:mod:`anchoring.replay.scoring`) are printed per family as a table, or as
``--json``. The recording format is in :mod:`anchoring.replay.recording` and ``PROTOCOL.md``.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Final

from anchoring.errors import AnchoringError
from anchoring.replay.recording import RecordedFrame, RecordingError, read_recording
from anchoring.replay.scoring import Outcome, score, scores_table

TOPIC: Final = "/anchoring/percepts"
MESSAGE_TYPE: Final = "anchoring_msgs/PerceptArray"
FRAMES: Final = "/anchoring/perception/frames"
STATUS: Final = "/anchoring/perception/status"
SETTLE_S: Final = 60.0  # how long a window may take the server
POLL_S: Final = 0.02


class ReplayError(AnchoringError):
    """The replay could not be carried out (the server is unreachable or stopped answering)."""


def _outcomes(values: Sequence[Mapping[str, Any]]) -> list[Outcome]:
    return [Outcome(int(o["percept"]), str(o["symbol"]), str(o["action"])) for o in values]


async def replay_local(
    frames: Sequence[RecordedFrame], *, tracker: bool = True, model_path: Path | None = None
) -> list[list[Outcome] | None]:
    """Anchor ``frames`` in this process as the server does (the shipped model, or the one
    at ``model_path``, and, unless ``tracker`` is false, the tracker of unperceived
    anchors), an anchor space per run.

    Raises:
        MatchModelError: the model cannot be loaded.
    """
    from anchoring.replay.local import LocalAnchoring

    local = LocalAnchoring(tracker=tracker, model_path=model_path)
    out: list[list[Outcome] | None] = []
    for frame in frames:
        report = await local.manager(frame.run).process(frame.decoded.percepts, local.stamp(frame))
        out.append([Outcome(o.percept, o.symbol, o.action.value) for o in report.outcomes])
    return out


async def replay_server(
    frames: Sequence[RecordedFrame],
    url: str,
    *,
    speed: str = "max",
    window: int = 32,
    progress: Any = None,
) -> list[list[Outcome] | None]:
    """Publish ``frames`` to the server at ``url``; return what became of their percepts.

    Raises:
        ReplayError: the server cannot be reached, or does not deal with a window in time.
    """
    # The project's rosbridge client (it lives with the dialogue bridge, its first user).
    from dialogue_bridge.client import RosbridgeClient
    from dialogue_bridge.errors import BridgeConnectionError, ServiceCallError

    by_stamp: dict[float, list[Outcome]] = {}
    try:
        async with RosbridgeClient(url, timeout=10.0, id_prefix="anchor_replay") as client:
            await client.advertise(TOPIC, MESSAGE_TYPE)
            start_wall, start_stamp = time.monotonic(), frames[0].stamp if frames else 0.0
            after = min((f.stamp for f in frames), default=0.0) - 1e-3
            for begin in range(0, len(frames), window):
                batch = frames[begin : begin + window]
                handled = await _handled(client)
                for frame in batch:
                    if speed == "recorded":
                        due = start_wall + (frame.stamp - start_stamp)
                        await asyncio.sleep(max(0.0, due - time.monotonic()))
                    await client.publish(TOPIC, frame.message, msg_id=f"line:{frame.line}")
                await _settle(client, handled + len(batch))
                after = await _collect(client, after, by_stamp)
                if progress is not None:
                    progress.update(len(batch))
    except (BridgeConnectionError, ServiceCallError) as exc:
        raise ReplayError(f"cannot replay into {url}: {exc}") from exc
    return [by_stamp.get(frame.stamp) for frame in frames]


async def _handled(client: Any) -> int:
    """Frames the server has dealt with so far: anchored, refused or dropped."""
    s = await client.call_service(STATUS, {})
    return sum(int(s[k]) for k in ("frames", "invalid", "failed", "duplicates", "dropped"))


async def _settle(client: Any, target: int) -> None:
    deadline = time.monotonic() + SETTLE_S
    while await _handled(client) < target:
        if time.monotonic() > deadline:
            raise ReplayError(f"the server did not deal with the frames in {SETTLE_S:.0f} s")
        await asyncio.sleep(POLL_S)  # the server is anchoring: ask again shortly


async def _collect(client: Any, after: float, into: dict[float, list[Outcome]]) -> float:
    """Read the outcomes of the frames anchored after ``after``; return the newest stamp."""
    while True:
        values = await client.call_service(FRAMES, {"after": after, "limit": 1024})
        reported = values.get("frames", [])
        for frame in reported:
            into[float(frame["stamp"])] = _outcomes(frame["outcomes"])
            after = max(after, float(frame["stamp"]))
        if len(reported) < 1024:
            return after


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="anchor-replay", description=__doc__.splitlines()[0])
    parser.add_argument("recording", type=Path, help="JSON Lines, one PerceptArray per line")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--url", default="ws://127.0.0.1:9090/", help="the server's WebSocket")
    where.add_argument("--local", action="store_true", help="anchor in this process")
    parser.add_argument(
        "--no-tracker", action="store_true", help="--local: without the tracker (the server has it)"
    )
    parser.add_argument("--model", type=Path, help="--local: this match model file")
    parser.add_argument("--speed", choices=["max", "recorded"], default="max")
    parser.add_argument("--window", type=int, default=32, help="frames in flight at --speed max")
    parser.add_argument("--json", action="store_true", help="print the scores as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.model is not None and not args.local:
        parser.error("--model applies to --local (a server loads its own model)")
    if not 1 <= args.window <= 64:
        parser.error("--window must be between 1 and 64 (the server queues 64 frames)")
    try:
        frames = list(read_recording(args.recording))
    except (RecordingError, OSError) as exc:
        print(f"anchor-replay: {args.recording}: {exc}", file=sys.stderr)
        return 2
    from tqdm import tqdm

    with tqdm(
        total=len(frames), unit="frame", disable=args.quiet or args.local, file=sys.stderr
    ) as bar:
        try:
            if args.local:
                outcomes = asyncio.run(
                    replay_local(frames, tracker=not args.no_tracker, model_path=args.model)
                )
            else:
                outcomes = asyncio.run(
                    replay_server(
                        frames, args.url, speed=args.speed, window=args.window, progress=bar
                    )
                )
        except AnchoringError as exc:
            print(f"anchor-replay: {exc}", file=sys.stderr)
            return 1
    scores = score(frames, outcomes)
    if args.json:
        print(json.dumps({k: v.as_dict() for k, v in scores.items()}, indent=1))
    else:
        where_ = "locally" if args.local else f"into {args.url}"
        print(f"{args.recording}: {len(frames)} frames replayed {where_}\n")
        print(scores_table(scores))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

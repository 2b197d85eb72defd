"""Recordings: percept streams with ground truth, as JSON Lines (``PROTOCOL.md``).

One line per frame: an ``anchoring_msgs/PerceptArray`` message as published on
``/anchoring/percepts`` (``header``, ``percepts``, optional ``partition``), with three optional
fields that the server ignores and a scorer reads:

* per percept, ``truth``: the id of the physical object it shows (an integer; 0: no object,
  clutter or a bad segment; absent or ``null``: unknown, not scored);
* per line, ``family``: the kind of situation the frame belongs to (``"moved_unseen"``),
  scored separately;
* per line, ``run``: an episode; object ids are scoped to it, and ``anchor-replay --local``
  anchors each run in an anchor space of its own.

::

    {"header": {"stamp": {"sec": 1700000000, "nanosec": 0}, "frame_id": "map"},
     "family": "moved_unseen", "run": "7",
     "percepts": [{"class": "cup", "position": {...}, "extent": {...},
                   "color_histogram": [...], "fsum": [...], "truth": 3}]}
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, Final

from anchoring.errors import AnchoringError, InvalidAnchorError
from anchoring.perception.messages import PerceptMessage, decode_message, encode_message
from anchoring.perception.percept import PerceptAttributes

MAX_LINE: Final = 16 * 1024 * 1024
_EXTRA_LINE: Final = ("family", "run")


class RecordingError(AnchoringError):
    """A recording cannot be read: the message names the line and the field."""


@dataclass(frozen=True, slots=True)
class RecordedFrame:
    """One line of a recording.

    Attributes:
        line: its line number (from 1).
        message: the message to publish (without the scorer's fields).
        decoded: the same message decoded, as the server decodes it.
        truth: per percept, the object id (``None``: unknown).
        family: the situation's name ("" when the line has none).
        run: the episode ("" when the line has none).
    """

    line: int
    message: Mapping[str, Any]
    decoded: PerceptMessage
    truth: tuple[int | None, ...]
    family: str = ""
    run: str = ""

    @property
    def stamp(self) -> float:
        return self.decoded.stamp


def _text(doc: Mapping[str, Any], key: str, line: int) -> str:
    value = doc.get(key, "")
    if value is None:
        return ""
    if isinstance(value, int) and not isinstance(value, bool):
        value = str(value)
    if not isinstance(value, str) or len(value) > 200:
        raise RecordingError(f"line {line}: {key} must be a string of at most 200 characters")
    return value


def _truth(percept: Any, line: int, index: int) -> int | None:
    value = percept.get("truth") if isinstance(percept, Mapping) else None
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise RecordingError(f"line {line}: percepts[{index}].truth must be an integer >= 0")
    return value


def parse_line(text: str, line: int) -> RecordedFrame:
    """One line of a recording.

    Raises:
        RecordingError: the line is not JSON, or not a valid percept message.
    """
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise RecordingError(f"line {line}: not JSON ({exc.msg} at column {exc.colno})") from exc
    if not isinstance(doc, dict):
        raise RecordingError(f"line {line}: a frame must be a JSON object")
    percepts = doc.get("percepts")
    truth = (
        tuple(_truth(p, line, i) for i, p in enumerate(percepts))
        if isinstance(percepts, list)
        else ()
    )
    message = {k: v for k, v in doc.items() if k not in _EXTRA_LINE}
    if isinstance(percepts, list):
        message["percepts"] = [
            {k: v for k, v in p.items() if k != "truth"} if isinstance(p, dict) else p
            for p in percepts
        ]
    try:
        decoded = decode_message(message)
    except InvalidAnchorError as exc:
        raise RecordingError(f"line {line}: {exc}") from exc
    return RecordedFrame(
        line, message, decoded, truth, _text(doc, "family", line), _text(doc, "run", line)
    )


def read_recording(source: Path | IO[str]) -> Iterator[RecordedFrame]:
    """The frames of a recording, in file order; blank lines are skipped.

    Raises:
        RecordingError: a line cannot be read (its number is in the message).
        OSError: the file cannot be opened.
    """
    stream = source.open(encoding="utf-8") if isinstance(source, Path) else source
    try:
        for number, text in enumerate(stream, start=1):
            if len(text) > MAX_LINE:
                raise RecordingError(f"line {number}: longer than {MAX_LINE} bytes")
            if text.strip():
                yield parse_line(text, number)
    finally:
        if isinstance(source, Path):
            stream.close()


def frame_line(
    percepts: Sequence[PerceptAttributes],
    truth: Sequence[int | None],
    *,
    stamp: float,
    family: str = "",
    run: str = "",
    partition: str = "",
) -> dict[str, Any]:
    """The JSON object of one recorded frame."""
    message = encode_message(percepts, stamp=stamp, frame_id="map", partition=partition)
    for doc, object_id in zip(message["percepts"], truth, strict=True):
        if object_id is not None:
            doc["truth"] = int(object_id)
    if family:
        message["family"] = family
    if run:
        message["run"] = run
    return message


def write_recording(lines: Iterable[Mapping[str, Any]], out: IO[str]) -> int:
    """Write frames (from :func:`frame_line`) as JSON Lines; return how many."""
    count = 0
    for line in lines:
        out.write(json.dumps(line, separators=(",", ":")) + "\n")
        count += 1
    return count

"""Scores of a replayed recording: what became of each percept against its ``truth`` id.

Scored as if the anchor space held none of the recording's objects before it (a fresh
database, or ``--local``). Objects are ``(run, truth)`` pairs and anchors ``(run, symbol)``
pairs: runs are scored as separate episodes; percepts of no object
(``truth`` 0) and of unknown ones are not scored. Per family, and over everything:

* **acquire accuracy**: an object's first sighting got a *new* anchor (``acquired``, with a
  symbol no other object had);
* **re-acquire accuracy**: a later sighting got the object's anchor, the one its first
  sighting got (``reacquired``, same symbol);
* **the confusion of acquire and re-acquire**: first sightings that re-acquired an anchor
  (``merged``: the object was taken for another), later sightings that got a new anchor
  (``split``: the object was not recognised) or another object's anchor (``other``);
* **identity switches** and **IDF1** (:func:`anchoring.matching.metrics.sequence_scores`);
* **frames not anchored**: frames the server refused, dropped or never reported.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

from anchoring.matching.metrics import sequence_scores
from anchoring.replay.recording import RecordedFrame

ALL: Final = "all"


@dataclass(frozen=True, slots=True)
class Outcome:
    """What the anchoring did with one percept."""

    percept: int
    symbol: str
    action: str  # "acquired" or "reacquired"


@dataclass(frozen=True, slots=True)
class FamilyScores:
    """The scores of one family (module docs)."""

    family: str
    frames: int
    not_anchored: int
    objects: int
    acquire_n: int
    acquire_ok: int
    reacquire_n: int
    reacquire_ok: int
    id_switches: int
    idf1: float
    merged: int = 0
    split: int = 0
    other: int = 0

    @property
    def acquire_accuracy(self) -> float | None:
        return self.acquire_ok / self.acquire_n if self.acquire_n else None

    @property
    def reacquire_accuracy(self) -> float | None:
        return self.reacquire_ok / self.reacquire_n if self.reacquire_n else None

    def as_dict(self) -> dict[str, Any]:
        return {
            "family": self.family,
            "frames": self.frames,
            "not_anchored": self.not_anchored,
            "objects": self.objects,
            "acquire": {"n": self.acquire_n, "correct": self.acquire_ok,
                        "accuracy": self.acquire_accuracy},
            "reacquire": {"n": self.reacquire_n, "correct": self.reacquire_ok,
                          "accuracy": self.reacquire_accuracy},
            "confusion": {"merged": self.merged, "split": self.split, "other": self.other},
            "id_switches": self.id_switches,
            "idf1": self.idf1,
        }  # fmt: skip


@dataclass(slots=True)
class _Tally:
    frames: int = 0
    not_anchored: int = 0
    acquire_n: int = 0
    acquire_ok: int = 0
    reacquire_n: int = 0
    reacquire_ok: int = 0
    merged: int = 0
    split: int = 0
    other: int = 0


def score(
    frames: Sequence[RecordedFrame], outcomes: Sequence[Sequence[Outcome] | None]
) -> dict[str, FamilyScores]:
    """Scores per family, and over all frames (key :data:`ALL`), in file order.

    ``outcomes[i]`` is what became of the percepts of ``frames[i]`` (``None``: the frame
    was not anchored).

    Raises:
        ValueError: ``outcomes`` does not have one entry per frame.
    """
    if len(outcomes) != len(frames):
        raise ValueError(f"{len(outcomes)} outcomes for {len(frames)} frames")
    anchor_of: dict[tuple[str, int], str] = {}  # object → the anchor its first sighting got
    owner: dict[tuple[str, str], tuple[str, int]] = {}  # (run, symbol) → first object
    numbers: dict[tuple[str, int], int] = {}  # object → an int id for sequence_scores
    tallies: dict[str, _Tally] = defaultdict(_Tally)
    pairs: dict[str, list[list[tuple[int, str]]]] = defaultdict(list)
    for frame, frame_outcomes in zip(frames, outcomes, strict=True):
        families = (frame.family or "-", ALL)
        for family in families:
            tallies[family].frames += 1
        if frame_outcomes is None:
            for family in families:
                tallies[family].not_anchored += 1
            continue
        seen: list[tuple[int, str]] = []
        for outcome in frame_outcomes:
            truth = frame.truth[outcome.percept] if outcome.percept < len(frame.truth) else None
            if not truth:
                continue
            obj = (frame.run, truth)
            number = numbers.setdefault(obj, len(numbers) + 1)
            # Anchors are scoped to their run too: each run is its own episode.
            seen.append((number, f"{frame.run}\x00{outcome.symbol}"))
            first = owner.setdefault((frame.run, outcome.symbol), obj)
            expected = anchor_of.get(obj)
            for family in families:
                tally = tallies[family]
                if expected is None:
                    tally.acquire_n += 1
                    tally.acquire_ok += outcome.action == "acquired" and first == obj
                    tally.merged += outcome.action != "acquired"
                else:
                    tally.reacquire_n += 1
                    tally.reacquire_ok += (
                        outcome.action == "reacquired" and outcome.symbol == expected
                    )
                    tally.split += outcome.action == "acquired"
                    tally.other += outcome.action != "acquired" and outcome.symbol != expected
            anchor_of.setdefault(obj, outcome.symbol)
        for family in families:
            pairs[family].append(seen)
    out = {}
    for family, tally in tallies.items():
        sequence = sequence_scores(pairs[family])
        out[family] = FamilyScores(
            family,
            tally.frames,
            tally.not_anchored,
            sequence.objects,
            tally.acquire_n,
            tally.acquire_ok,
            tally.reacquire_n,
            tally.reacquire_ok,
            sequence.id_switches,
            sequence.idf1,
            tally.merged,
            tally.split,
            tally.other,
        )
    return dict(sorted(out.items(), key=lambda item: (item[0] == ALL, item[0])))


def scores_table(scores: Mapping[str, FamilyScores]) -> str:
    """A markdown table, one row per family and one for all."""

    def rate(ok: int, n: int) -> str:
        return f"{ok / n:.1%} ({ok}/{n})" if n else "—"

    lines = [
        "| family | frames | not anchored | objects | acquire | re-acquire | merged | split "
        "| other | ID switches | IDF1 |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for s in scores.values():
        lines.append(
            f"| {s.family} | {s.frames} | {s.not_anchored} | {s.objects} | "
            f"{rate(s.acquire_ok, s.acquire_n)} | {rate(s.reacquire_ok, s.reacquire_n)} | "
            f"{s.merged} | {s.split} | {s.other} | {s.id_switches} | {s.idf1:.3f} |"
        )
    return "\n".join(lines)

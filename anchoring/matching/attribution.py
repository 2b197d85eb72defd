"""Why anchoring went wrong: the pre-filter or the model, for each object's first wrong decision.

A wrong decision has one of two causes (issue 11): the **pre-filter** never proposed the
object's anchor, at any level, so no model could have chosen it; or it was proposed and the
**model** (with the appearance rules and the assignment) refused it, or took another anchor.
:func:`replay_attributed` anchors a recording as ``anchor-replay --local`` does, and before
each frame asks every level of the pre-filter whether it would propose each percept's true
anchor. Only an object's *first* wrong decision is blamed: after it, the object follows the
wrong anchor, and its later errors are consequences. An object that perception split into
two segments in that frame (over-segmentation) is marked: no matcher can undo that.

The definitions of right and wrong are :mod:`anchoring.replay.scoring`'s (the first sighting
must acquire an anchor no other object had; a later one must re-acquire the anchor the first
got): the blamed errors are the first of those it counts as ``merged``, ``split`` and
``other``.
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

from anchoring.management import AnchorManager
from anchoring.perception.percept import PerceptAttributes
from anchoring.replay.local import LocalAnchoring
from anchoring.replay.recording import RecordedFrame
from anchoring.replay.scoring import ALL, Outcome


class Blame(StrEnum):
    """What made a wrong decision."""

    PREFILTER = "pre-filter"  # the true anchor was never proposed
    MODEL = "model"  # it was proposed (or there was none to propose) and the decision erred


class ErrorKind(StrEnum):
    """The confusion cell of a wrong decision (:mod:`anchoring.replay.scoring`)."""

    MERGED = "merged"  # a first sighting took an existing anchor
    SPLIT = "split"  # a later sighting got a new anchor
    OTHER = "other"  # a later sighting took another object's anchor


@dataclass(frozen=True, slots=True)
class FirstError:
    """An object's first wrong decision."""

    family: str
    run: str
    line: int  # of the recording
    truth: int
    kind: ErrorKind
    blame: Blame
    oversegmented: bool  # the object was more than one percept in that frame
    recovered: bool = False  # split / other: a later sighting got the object's anchor back


def proposes(manager: AnchorManager, percept: PerceptAttributes, symbol: str) -> bool:
    """Whether any level of the manager's pre-filter proposes ``symbol`` for ``percept``."""
    color, size = manager.predicates(percept)
    seen: set[str] = set()
    for level in manager.config.match.levels:
        if symbol in manager.matcher.candidates(percept, level, color, size, seen):
            return True
    return False


async def replay_attributed(
    frames: Sequence[RecordedFrame], *, tracker: bool = True, model_path: Path | None = None
) -> tuple[list[list[Outcome] | None], list[FirstError]]:
    """Anchor ``frames`` as :func:`anchoring.replay.cli.replay_local` does; the outcomes and
    the first wrong decision of every object that had one, in file order.

    Raises:
        MatchModelError: the model cannot be loaded.
    """
    local = LocalAnchoring(tracker=tracker, model_path=model_path)
    anchor_of: dict[tuple[str, int], str] = {}  # object → the anchor its first sighting got
    owner: dict[tuple[str, str], tuple[str, int]] = {}  # (run, symbol) → first object
    erred: set[tuple[str, int]] = set()
    recovered: set[tuple[str, int]] = set()
    errors: list[FirstError] = []
    out: list[list[Outcome] | None] = []
    for frame in frames:
        manager = local.manager(frame.run)
        percepts = frame.decoded.percepts
        truth = [frame.truth[i] if i < len(frame.truth) else None for i in range(len(percepts))]
        proposed: dict[int, bool] = {}
        for i, obj_id in enumerate(truth):
            expected = anchor_of.get((frame.run, obj_id)) if obj_id else None
            live = manager.space.index.get(expected) if expected is not None else None
            if live is not None and (frame.run, obj_id) not in erred:
                proposed[i] = proposes(manager, percepts[i], live.symbol)
        report = await manager.process(percepts, local.stamp(frame))
        outcomes = [Outcome(o.percept, o.symbol, o.action.value) for o in report.outcomes]
        out.append(outcomes)
        counts = Counter(x for x in truth if x)
        for o in outcomes:
            obj_id = truth[o.percept]
            if not obj_id:
                continue
            obj = (frame.run, obj_id)
            owned = owner.setdefault((frame.run, o.symbol), obj) == obj
            first_sighting = obj not in anchor_of
            expected = anchor_of.setdefault(obj, o.symbol)
            kind = _kind(o, expected, first_sighting=first_sighting, owned=owned)
            if kind is None and obj in erred:
                recovered.add(obj)
            if kind is None or obj in erred:
                continue
            erred.add(obj)
            blame = Blame.PREFILTER if proposed.get(o.percept) is False else Blame.MODEL
            family, split = frame.family or "-", counts[obj_id] > 1
            errors.append(FirstError(family, frame.run, frame.line, obj_id, kind, blame, split))
    return out, [
        # a merged object "recovers" nothing: its anchor was another's from the start
        dataclasses.replace(e, recovered=True)
        if (e.run, e.truth) in recovered and e.kind is not ErrorKind.MERGED
        else e
        for e in errors
    ]


def _kind(o: Outcome, expected: str, *, first_sighting: bool, owned: bool) -> ErrorKind | None:
    """The error of outcome ``o`` for an object whose anchor is ``expected`` (``owned``: no
    other object had ``o.symbol`` first); ``None``: right."""
    if first_sighting:  # this outcome made `expected` the object's anchor
        return None if o.action == "acquired" and owned else ErrorKind.MERGED
    if o.action == "acquired":
        return ErrorKind.SPLIT
    return None if o.symbol == expected else ErrorKind.OTHER


def blame_table(errors: Sequence[FirstError]) -> str:
    """Per family (and over all): first wrong decisions, by cause, kind and over-segmentation."""
    families = sorted({e.family for e in errors})
    lines = [
        "| family | first wrong decisions | the model refused or took another | the pre-filter "
        "never proposed it | merged / split / other | over-segmented | got its anchor back |",
        "|---|---:|---:|---:|---|---:|---:|",
    ]
    for family in [*families, ALL]:
        mine = [e for e in errors if family in (ALL, e.family)]
        kinds = Counter(e.kind for e in mine)
        lines.append(
            f"| {family} | {len(mine)} | {sum(e.blame is Blame.MODEL for e in mine)} | "
            f"{sum(e.blame is Blame.PREFILTER for e in mine)} | "
            f"{kinds[ErrorKind.MERGED]} / {kinds[ErrorKind.SPLIT]} / {kinds[ErrorKind.OTHER]} | "
            f"{sum(e.oversegmented for e in mine)} | {sum(e.recovered for e in mine)} |"
        )
    return "\n".join(lines)

"""Ranking the categories present in the anchor space for a request (pure, no I/O).

Issue 3 item 3, per category and never per anchor:

1. *exact*: a category is the requested sense (or is named by the word);
2. *subsumed*: the sense is on a hypernym path of the category; ranked by the
   shortest-path similarity ``1 / (len + 1)`` (Eq. 6.1) to the sense;
3. when no sense subsumes anything present: compounds with the word as modifier
   (``dairy`` -> dairy_product), then the *backoff*: the hypernyms one, then two levels up
   with the near senses of their lemma (``comestible`` -> food, both senses); only what
   they subsume is offered, ranked by similarity to the requested sense — so "eatable"
   offers milk and bread, never detergent or a spoon, although by path similarity alone
   ``detergent.n.01`` scores as high as ``pasta.n.02``;
4. otherwise the most similar categories (*similar*), above a floor, or nothing (*none*).

When the best score is shared by several categories, the answer is their lowest common
ancestor (*ancestor*), unless that ancestor is too general to tell a user anything
("physical entity").

Verbs rank categories by the evidence that they afford the verb (WordNet links of
:mod:`semantic.resolve`, glosses of the categories, ConceptNet edges).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Final

import numpy as np

from semantic.closures import CategoryClosures, Closures, closest, nearest_ancestor
from semantic.concepts import Role, SynsetRecord
from semantic.resolve import WordEntry
from semantic.similarity import Depths, lowest_common_ancestors

# Ancestors that say nothing to a user: the top of the noun hierarchy and bare "artifact".
TOO_GENERAL: Final = frozenset(
    {
        "entity.n.01",
        "physical_entity.n.01",
        "abstraction.n.06",
        "object.n.01",
        "whole.n.02",
        "matter.n.03",
        "substance.n.01",
        "substance.n.07",
        "artifact.n.01",
        "instrumentality.n.03",
        "causal_agent.n.01",
        "thing.n.12",
        "part.n.01",
        "relation.n.01",
    }
)


class AnswerType(StrEnum):
    EXACT = "exact"
    SUBSUMED = "subsumed"
    SIMILAR = "similar"
    ANCESTOR = "ancestor"
    NONE = "none"


class Relation(StrEnum):
    """Why a category is a candidate."""

    EXACT = "exact"
    SUBSUMED = "subsumed"  # an instance of the requested sense
    BACKOFF = "backoff"  # an instance of a hypernym of the requested sense
    AFFORDS = "affords"  # affords the requested verb
    SIMILAR = "similar"


@dataclass(frozen=True, slots=True)
class CategoryRef:
    category: str
    synset: str


@dataclass(frozen=True, slots=True)
class RankedCategory:
    category: str
    synset: str
    score: float
    relation: Relation
    role: Role | None = None
    evidence: str = ""


@dataclass(frozen=True, slots=True)
class Ranking:
    """The ranked categories of one request, before anchors are picked."""

    answer_type: AnswerType
    ranked: tuple[RankedCategory, ...] = ()
    tied: tuple[str, ...] = ()  # categories sharing the best score
    ancestor: str | None = None  # synset
    reason: str = ""
    senses: tuple[str, ...] = ()  # every sense considered
    used: tuple[str, ...] = ()  # the senses the answer comes from


@dataclass(frozen=True, slots=True)
class RankConfig:
    min_similarity: float = 0.1
    min_ancestor_depth: int = 4
    similar_floor: float = 0.25  # verb evidence by similarity to an afforded synset
    too_general: frozenset[str] = field(default=TOO_GENERAL)


def _none(reason: str, senses: Sequence[str] = ()) -> Ranking:
    return Ranking(AnswerType.NONE, reason=reason, senses=tuple(senses))


def _tie_and_ancestor(
    ranked: list[RankedCategory],
    records: Mapping[str, SynsetRecord],
    config: RankConfig,
) -> tuple[tuple[str, ...], str | None]:
    if not ranked:
        return (), None
    best = ranked[0].score
    tied = [r for r in ranked if abs(r.score - best) < 1e-9]
    if len({r.synset for r in tied}) < 2:
        return tuple(r.category for r in tied), None
    tied_records = [records[r.synset] for r in tied if r.synset in records]
    lcas = lowest_common_ancestors(tied_records, Depths(records))
    ancestor = None
    for name in lcas:
        record = records.get(name)
        if (
            record is not None
            and name not in config.too_general
            and record.depth >= config.min_ancestor_depth
        ):
            ancestor = name
            break
    return tuple(r.category for r in tied), ancestor


def _sorted(ranked: Iterable[RankedCategory]) -> list[RankedCategory]:
    return sorted(ranked, key=lambda r: (-r.score, r.category))


def closures_of(
    present: Sequence[CategoryRef], records: Mapping[str, SynsetRecord]
) -> CategoryClosures:
    """The distance matrix of ``present`` (callers that rank often keep it per set)."""
    return CategoryClosures([ref.synset for ref in present], records)


def _subsumed_by(
    present: Sequence[CategoryRef],
    closures: Closures,
    senses: Sequence[SynsetRecord],
    skip: set[str],
    relation: Relation,
) -> tuple[list[RankedCategory], set[str]]:
    """The categories some sense is a hypernym of (or equal to), scored by Eq. 6.1 on the
    hypernym distance to the nearest such sense (the first of equally near ones)."""
    out: list[RankedCategory] = []
    used: set[str] = set()
    depths, which = nearest_ancestor(closures, [s.name for s in senses])
    for i in np.flatnonzero(which >= 0).tolist():
        ref = present[i]
        if ref.category in skip:
            continue
        best_s = senses[which[i]].name
        used.add(best_s)
        out.append(
            RankedCategory(
                ref.category, ref.synset, 1.0 / (int(depths[i]) + 1), relation, None, best_s
            )
        )
    return out, used


def _finish(
    group: Relation,
    ranked: list[RankedCategory],
    records: Mapping[str, SynsetRecord],
    config: RankConfig,
    *,
    reason: str,
    senses: Sequence[str],
    used: Iterable[str],
) -> Ranking:
    """Order a candidate group, find its ties and their ancestor, and type the answer."""
    ranked = _sorted(ranked)
    tied, ancestor = _tie_and_ancestor(ranked, records, config)
    if group is Relation.EXACT:
        answer_type, ancestor = AnswerType.EXACT, None
    elif group is Relation.SIMILAR:
        answer_type, ancestor = AnswerType.SIMILAR, None
    elif ancestor is not None:
        answer_type = AnswerType.ANCESTOR
    elif group is Relation.BACKOFF:
        # One best category of a hypernym's kind: an alternative, said with the hypernym
        # ("no wine, but there is some alcohol: beer-1").
        answer_type, ancestor = AnswerType.SIMILAR, ranked[0].evidence or None
    else:
        answer_type = AnswerType.SUBSUMED
    return Ranking(
        answer_type,
        tuple(ranked),
        tied,
        ancestor,
        reason,
        tuple(senses),
        tuple(dict.fromkeys(used)),
    )


def rank_noun(
    entry: WordEntry,
    present: Sequence[CategoryRef],
    records: Mapping[str, SynsetRecord],
    config: RankConfig | None = None,
    *,
    closures: Closures | None = None,
) -> Ranking:
    """Rank the present categories for a requested noun.

    ``closures`` are the distances of ``present`` (:func:`closures_of`), built here when
    not given. Reads only ``records`` and ``closures``: no WordNet.
    """
    config = config or RankConfig()
    closures = closures if closures is not None else closures_of(present, records)
    key = entry.key
    senses = [records[s] for s in entry.senses if s in records]
    sense_names = [s.name for s in senses]
    named = {ref.category for ref in present if ref.category in (key, entry.form)}
    if not senses and not named:
        return _none(f"unknown word {key.replace('_', ' ')!r} (not in WordNet 3.0)")
    if not present:
        return _none("the anchor space is empty", sense_names)
    exact = [
        RankedCategory(ref.category, ref.synset, 1.0, Relation.EXACT, None, ref.synset)
        for ref in present
        if ref.category in named or ref.synset in entry.senses
    ]
    exact_cats = {r.category for r in exact}
    subsumed, used = _subsumed_by(present, closures, senses, exact_cats, Relation.SUBSUMED)
    label = key.replace("_", " ")
    if exact:
        ranked = _sorted(exact) + _sorted(subsumed)
        ranking = _finish(
            Relation.EXACT,
            ranked,
            records,
            config,
            reason=f"{label!r} names a category present",
            senses=sense_names,
            used=[r.synset for r in exact] + sorted(used),
        )
        return ranking
    if subsumed:
        return _finish(
            Relation.SUBSUMED,
            subsumed,
            records,
            config,
            reason=f"categories that are kinds of {label!r}",
            senses=sense_names,
            used=sorted(used),
        )
    compounds = [records[c] for c in entry.compounds if c in records]
    found, used = _subsumed_by(present, closures, compounds, set(), Relation.SUBSUMED)
    if found:
        names = ", ".join(sorted(used))
        return _finish(
            Relation.SUBSUMED,
            found,
            records,
            config,
            reason=f"{label!r} read as {names}",
            senses=sense_names + [c.name for c in compounds],
            used=sorted(used),
        )
    # English compounds are head-final: an orange juice is a juice, a black pepper a pepper.
    # WordNet does not always say so (orange_juice.n.01 is a beverage, not a juice.n.01).
    heads = {w for w in {key, *(s.split(".", 1)[0] for s in entry.senses)} if "_" not in w}
    if heads:
        headed = [
            ref
            for ref in present
            if ref.category.rpartition("_")[2] in heads and "_" in ref.category
        ]
        if headed:
            return _finish(
                Relation.SUBSUMED,
                [
                    RankedCategory(
                        ref.category, ref.synset, 0.5, Relation.SUBSUMED, None, ref.synset
                    )
                    for ref in headed
                ],
                records,
                config,
                reason=f"categories whose name ends in {label!r} (its head noun)",
                senses=sense_names,
                used=[],
            )
    row = {ref.category: i for i, ref in enumerate(present)}
    for level, nodes in enumerate(entry.backoff, start=1):
        node_records = [records[n] for n in nodes if n in records]
        group, used = _subsumed_by(present, closures, node_records, set(), Relation.BACKOFF)
        if not group:
            continue
        scores, _ = closest(closures, senses)
        rescored = [
            RankedCategory(
                item.category,
                item.synset,
                float(scores[row[item.category]]),
                Relation.BACKOFF,
                None,
                item.evidence,
            )
            for item in group
        ]
        names = ", ".join(sorted(used))
        return _finish(
            Relation.BACKOFF,
            rescored,
            records,
            config,
            reason=(
                f"no kind of {label!r} is present; backed off {level} level"
                f"{'s' if level > 1 else ''} to {names}"
            ),
            senses=sense_names,
            used=sorted(used),
        )
    scores, which = closest(closures, senses)
    similar = [
        RankedCategory(
            present[i].category,
            present[i].synset,
            float(scores[i]),
            Relation.SIMILAR,
            None,
            senses[which[i]].name,
        )
        for i in np.flatnonzero((scores >= config.min_similarity) & (which >= 0)).tolist()
    ]
    if not similar:
        return _none(f"nothing like {label!r} is present", sense_names)
    return _finish(
        Relation.SIMILAR,
        similar,
        records,
        config,
        reason=f"no kind of {label!r} is present; the most similar categories",
        senses=sense_names,
        used=sorted({r.evidence for r in similar}),
    )

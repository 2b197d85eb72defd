"""Affordances: which present categories afford a verb, and which verbs a noun affords.

Evidence, strongest first (weights in ``[0, 1]``):

* the category is an instance of a synset linked to the verb (:mod:`semantic.resolve`:
  derivational links "drink" -> beverage, "cut" -> cutter, "clean" -> cleansing agent, and
  gloss nouns "eat": "take in *solid food*");
* the category's own gloss names the verb ("spoon: ... used to *stir*"; 0.7), or the gloss
  of a hypernym up to two levels up ("cutlery: implements for *cutting* and *eating*"; 0.5);
* ConceptNet: ``X UsedFor V``, ``X CapableOf V`` (instruments), ``X ReceivesAction V``
  (objects), with ``X`` a category's lemma or a lemma of one of its near hypernyms;
* similarity (Eq. 6.1) of the category to a linked synset, scaled down (``stir`` ->
  stirrer ~ whisk), counted only when nothing gives direct evidence for a category.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np

from semantic.closures import Closures, similarities
from semantic.conceptnet.model import Edge, Rel, action_head
from semantic.concepts import Role, SynsetRecord
from semantic.ranking import (
    AnswerType,
    CategoryRef,
    RankConfig,
    RankedCategory,
    Ranking,
    Relation,
    _finish,
    _sorted,
    closures_of,
)
from semantic.resolve import WordEntry

GLOSS_SELF: Final = 0.7
GLOSS_HYPERNYM: Final = 0.5
SIMILARITY_SCALE: Final = 0.8
_REL_ROLE: Final = {
    Rel.USED_FOR.value: Role.INSTRUMENT,
    Rel.CAPABLE_OF.value: Role.INSTRUMENT,
    Rel.RECEIVES_ACTION.value: Role.OBJECT,
}


def conceptnet_strength(weight: float) -> float:
    """ConceptNet edge weight (1.0 for one source, more with agreement) -> ``[0.6, 0.9]``."""
    return min(0.9, 0.6 + 0.1 * max(weight, 0.0))


@dataclass(frozen=True, slots=True)
class LemmaIndex:
    """Lemma -> present categories named by it (distance 0) or by a near hypernym (1, 2)."""

    entries: Mapping[str, tuple[tuple[str, str, int], ...]]  # lemma -> (category, synset, d)

    @classmethod
    def build(
        cls,
        present: Sequence[CategoryRef],
        records: Mapping[str, SynsetRecord],
        too_general: frozenset[str],
        max_distance: int = 2,
    ) -> LemmaIndex:
        out: dict[str, dict[tuple[str, str], int]] = defaultdict(dict)
        for ref in present:
            out[ref.category][(ref.category, ref.synset)] = 0
            record = records.get(ref.synset)
            if record is None:
                continue
            for node, d in record.distances().items():
                if d > max_distance or node in too_general:
                    continue
                node_record = records.get(node)
                if node_record is None:
                    continue
                for lemma in node_record.lemmas:
                    slot = out[lemma]
                    key = (ref.category, ref.synset)
                    if d < slot.get(key, 99):
                        slot[key] = d
        return cls(
            {
                lemma: tuple(sorted((c, s, d) for (c, s), d in slots.items()))
                for lemma, slots in out.items()
            }
        )

    def categories(self, term: str) -> tuple[tuple[str, str, int], ...]:
        return self.entries.get(term, ())


@dataclass(frozen=True, slots=True)
class GlossHit:
    """A present category whose own gloss (``distance`` 0) or a near hypernym's names a
    verb; ``order`` is its place in the category's walk (distances, then gloss order)."""

    row: int  # position of the category in ``present``
    order: int
    node: str
    distance: int
    role: Role


@dataclass(frozen=True, slots=True)
class GlossIndex:
    """Verb -> the present categories whose gloss, or a hypernym's up to two levels up,
    names it: built once per set of categories, so that a verb's gloss evidence is a
    lookup instead of a walk over every category's hypernyms."""

    entries: Mapping[str, tuple[GlossHit, ...]]

    @classmethod
    def build(
        cls,
        present: Sequence[CategoryRef],
        records: Mapping[str, SynsetRecord],
        too_general: frozenset[str],
    ) -> GlossIndex:
        out: dict[str, list[GlossHit]] = defaultdict(list)
        for row, ref in enumerate(present):
            record = records.get(ref.synset)
            if record is None:
                continue
            order = 0
            for node, d in record.distances().items():
                if d > 2:
                    continue
                node_record = records.get(node) if d else record
                if node_record is None or node in too_general:
                    continue
                for gloss in node_record.gloss_verbs:
                    out[gloss.verb].append(GlossHit(row, order, node, d, gloss.role))
                    order += 1
        return cls({verb: tuple(hits) for verb, hits in out.items()})


def _better(old: RankedCategory | None, new: RankedCategory) -> bool:
    return old is None or new.score > old.score + 1e-12


def verb_scores(
    entry: WordEntry,
    present: Sequence[CategoryRef],
    records: Mapping[str, SynsetRecord],
    *,
    lemmas: LemmaIndex,
    edges: Iterable[Edge],
    config: RankConfig,
    closures: Closures | None = None,
    glosses: GlossIndex | None = None,
) -> dict[str, RankedCategory]:
    """Best evidence per category that it affords the verb of ``entry`` (the first
    offered of equally strong ones).

    ``closures`` are the distances of ``present`` and ``glosses`` its gloss verbs (both
    built here when not given).
    """
    best: dict[str, RankedCategory] = {}
    verbs = dict(entry.verbs) or {entry.key: 1.0}
    closures = closures if closures is not None else closures_of(present, records)
    if glosses is None:
        glosses = GlossIndex.build(present, records, config.too_general)

    def offer(item: RankedCategory) -> None:
        if _better(best.get(item.category), item):
            best[item.category] = item

    # Per category, evidence is offered in the order: linked synsets, then glosses. Offers
    # to different categories never compete, so each kind may go over all categories.
    below = [closures.depth_below(ev.synset) >= 0 for ev in entry.affords]
    for i in np.flatnonzero(np.any(below, axis=0)).tolist() if below else ():
        ref = present[i]
        for ev, under in zip(entry.affords, below, strict=True):
            if under[i]:
                offer(
                    RankedCategory(
                        ref.category,
                        ref.synset,
                        ev.weight,
                        Relation.AFFORDS,
                        ev.role,
                        f"{ev.source} {ev.synset}",
                    )
                )
    # Gloss evidence, in each category's walk order (its hypernyms by distance, then the
    # order of the verbs in each gloss).
    hits = sorted(
        ((hit, weight) for verb, weight in verbs.items() for hit in glosses.entries.get(verb, ())),
        key=lambda pair: (pair[0].row, pair[0].order),
    )
    for hit, weight in hits:
        ref = present[hit.row]
        base = GLOSS_SELF if hit.distance == 0 else GLOSS_HYPERNYM / hit.distance**0.5
        offer(
            RankedCategory(
                ref.category,
                ref.synset,
                round(base * weight, 4),
                Relation.AFFORDS,
                hit.role,
                f"wordnet:gloss {hit.node}",
            )
        )
    for edge in edges:
        role = _REL_ROLE.get(edge.rel)
        if role is None:
            continue
        strength = conceptnet_strength(edge.weight)
        for category, synset, d in lemmas.categories(edge.start):
            offer(
                RankedCategory(
                    category,
                    synset,
                    round(strength * (1.0 if d == 0 else 0.85), 4),
                    Relation.AFFORDS,
                    role,
                    f"conceptnet:{edge.rel} {edge.start}->{edge.end}",
                )
            )
    # Similarity to a linked synset only where nothing direct was found for a category.
    linked = [(records[e.synset], e) for e in entry.affords if e.synset in records]
    sims = [similarities(closures.lengths(target)) for target, _ in linked]
    near = np.any([v >= config.similar_floor for v in sims], axis=0) if sims else ()
    for i in np.flatnonzero(near & closures.has_record).tolist() if sims else ():
        ref = present[i]
        if ref.category in best:
            continue
        for (_, ev), sim_row in zip(linked, sims, strict=True):
            sim = float(sim_row[i])
            if sim < config.similar_floor:
                continue
            offer(
                RankedCategory(
                    ref.category,
                    ref.synset,
                    round(ev.weight * sim * SIMILARITY_SCALE, 4),
                    Relation.SIMILAR,
                    ev.role,
                    f"similar to {ev.synset}",
                )
            )
    return best


def rank_verb(
    entry: WordEntry,
    present: Sequence[CategoryRef],
    records: Mapping[str, SynsetRecord],
    *,
    lemmas: LemmaIndex,
    edges: Iterable[Edge],
    config: RankConfig | None = None,
    closures: Closures | None = None,
    glosses: GlossIndex | None = None,
) -> Ranking:
    """Rank the present categories by how well they afford the verb (``closures`` and
    ``glosses``: as for :func:`verb_scores`)."""
    config = config or RankConfig()
    label = entry.key.replace("_", " ")
    edges = list(edges)
    if not entry.senses and not edges:
        return Ranking(AnswerType.NONE, reason=f"unknown verb {label!r} (not in WordNet 3.0)")
    if not present:
        return Ranking(AnswerType.NONE, reason="the anchor space is empty", senses=entry.senses)
    scores = verb_scores(
        entry,
        present,
        records,
        lemmas=lemmas,
        edges=edges,
        config=config,
        closures=closures,
        glosses=glosses,
    )
    direct = [r for r in scores.values() if r.relation is Relation.AFFORDS]
    if direct:
        # Objects of the action before instruments at equal evidence: "something to eat"
        # is food first, a fork second.
        return _finish(
            Relation.AFFORDS,
            direct,
            records,
            config,
            reason=f"categories that afford {label!r}",
            senses=entry.senses,
            used=entry.senses,
        )
    similar = list(scores.values())
    if similar:
        return _finish(
            Relation.SIMILAR,
            similar,
            records,
            config,
            reason=f"nothing present is known to afford {label!r}; similar objects",
            senses=entry.senses,
            used=entry.senses,
        )
    return Ranking(
        AnswerType.NONE,
        reason=f"nothing present affords {label!r}",
        senses=entry.senses,
    )


def combine(
    noun: Ranking,
    verb_entry: WordEntry,
    verb: Ranking,
    *,
    scores: Mapping[str, RankedCategory],
    records: Mapping[str, SynsetRecord],
    config: RankConfig | None = None,
) -> Ranking:
    """Noun and verb together ("a fruit to cut"): the noun's candidates, those that afford
    the verb first."""
    config = config or RankConfig()
    if noun.answer_type is AnswerType.NONE:
        if verb.answer_type is AnswerType.NONE:
            return Ranking(
                AnswerType.NONE, reason=f"{noun.reason}; {verb.reason}", senses=noun.senses
            )
        return Ranking(
            verb.answer_type,
            verb.ranked,
            verb.tied,
            verb.ancestor,
            f"{noun.reason}; answered for the verb: {verb.reason}",
            verb.senses,
            verb.used,
        )
    label = verb_entry.key.replace("_", " ")
    combined: list[RankedCategory] = []
    afforded = 0
    for item in noun.ranked:
        v = scores.get(item.category)
        factor = v.score if v is not None and v.relation is Relation.AFFORDS else 0.0
        if factor > 0:
            afforded += 1
        combined.append(
            RankedCategory(
                item.category,
                item.synset,
                round(item.score * (0.5 + 0.5 * factor) + (1.0 if factor > 0 else 0.0), 6),
                item.relation,
                v.role if v is not None else None,
                item.evidence if v is None else f"{item.evidence}; {v.evidence}",
            )
        )
    if not afforded:
        reason = f"{noun.reason}; none of them is known to afford {label!r}"
        return Ranking(
            noun.answer_type, noun.ranked, noun.tied, noun.ancestor, reason, noun.senses, noun.used
        )
    combined = [
        RankedCategory(r.category, r.synset, r.score - 1.0, r.relation, r.role, r.evidence)
        if r.score >= 1.0
        else RankedCategory(r.category, r.synset, r.score / 2, r.relation, r.role, r.evidence)
        for r in _sorted(combined)
    ]
    group = Relation.EXACT if noun.answer_type is AnswerType.EXACT else Relation.SUBSUMED
    if noun.answer_type is AnswerType.SIMILAR:
        group = Relation.SIMILAR
    ranking = _finish(
        group,
        [r for r in combined if r.role is not None],
        records,
        config,
        reason=f"{noun.reason}, that afford {label!r}",
        senses=noun.senses + verb.senses,
        used=noun.used,
    )
    rest = [r for r in combined if r.role is None]
    return Ranking(
        ranking.answer_type,
        ranking.ranked + tuple(rest),
        ranking.tied,
        ranking.ancestor,
        ranking.reason,
        ranking.senses,
        ranking.used,
    )


@dataclass(frozen=True, slots=True)
class VerbOfNoun:
    """A verb that a noun's things afford."""

    verb: str
    role: Role
    score: float
    source: str


def noun_verbs(
    senses: Sequence[SynsetRecord],
    records: Mapping[str, SynsetRecord],
    edges: Iterable[Edge],
    too_general: frozenset[str],
    lemmatize_term: dict[str, str] | None = None,
) -> list[VerbOfNoun]:
    """Verbs afforded by a noun: glosses of its senses and near hypernyms, derivational
    links to verbs (stirrer -> stir), ConceptNet ``UsedFor``/``CapableOf``/``ReceivesAction``."""
    best: dict[str, VerbOfNoun] = {}

    def offer(item: VerbOfNoun) -> None:
        old = best.get(item.verb)
        if old is None or item.score > old.score:
            best[item.verb] = item

    for rank, sense in enumerate(senses):
        sense_weight = 1.0 / (1.0 + 0.25 * rank)
        for node, d in sense.distances().items():
            if d > 2 or node in too_general:
                continue
            record = sense if d == 0 else records.get(node)
            if record is None:
                continue
            base = GLOSS_SELF if d == 0 else GLOSS_HYPERNYM / d**0.5
            for gloss in record.gloss_verbs:
                offer(
                    VerbOfNoun(
                        gloss.verb,
                        gloss.role,
                        round(base * sense_weight, 4),
                        f"wordnet:gloss {node}",
                    )
                )
        for name in sense.derivations:
            if ".v." in name:
                # "knife" -> knife.v.01 "use a knife on": true but less telling than the
                # gloss ("used as a cutting instrument").
                offer(
                    VerbOfNoun(
                        name.split(".", 1)[0],
                        Role.INSTRUMENT,
                        round(0.6 * sense_weight, 4),
                        f"wordnet:derivation {name}",
                    )
                )
    for edge in edges:
        role = _REL_ROLE.get(edge.rel)
        if role is None:
            continue
        verb = (lemmatize_term or {}).get(edge.end) or action_head(edge.end)
        offer(
            VerbOfNoun(
                verb,
                role,
                round(conceptnet_strength(edge.weight), 4),
                f"conceptnet:{edge.rel} {edge.start}->{edge.end}",
            )
        )
    return sorted(best.values(), key=lambda v: (-v.score, v.verb))

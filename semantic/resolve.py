"""*Search*: resolve a word to senses and collect the synsets an answer needs (WordNet side).

Runs on the WordNet thread. For a noun or verb it finds the senses (lemma lookup, multiword
forms such as ``solid_food``, inflections through morphy, compounds with a shared head for
phrases WordNet lacks: "cleaning agent" -> ``cleansing_agent``), then explores the is-a
hierarchy around them: every hypernym path up to the root, the hyponyms (troponyms for verbs)
breadth first up to a bound, the hypernyms one and two levels up with the near senses of
their lemma (the *backoff* when a sense subsumes nothing present: ``comestible`` -> ``food``),
compound lemmas containing the word (``dairy`` -> ``dairy_product``) and, for verbs, the
objects that afford them through derivational links, verb frames and the gloss.

The result is a :class:`WordEntry` plus the :class:`~semantic.concepts.SynsetRecord` of every
synset reached; the ontology stores both, so the next request for the word needs no WordNet.
"""

from __future__ import annotations

from collections.abc import Container
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Final, Protocol

from semantic.concepts import CONCRETE_LEXNAMES, Role, SynsetRecord, role_of_lexname
from semantic.similarity import path_length


class WordSource(Protocol):
    """What a Search reads: :class:`semantic.wordnet.WordNet` (NLTK) or the compiled
    :class:`semantic.lexicon.Lexicon`, which give the same results."""

    def senses(self, word: str, pos: str) -> list[str]: ...

    def base_forms(self, word: str, pos: str) -> list[str]: ...

    def is_lemma(self, word: str, pos: str | None = None) -> bool: ...

    def compounds(self, token: str, pos: str = "n") -> list[str]: ...

    def record(self, name: str) -> SynsetRecord: ...

    def hyponym_closure(self, name: str, limit: int) -> list[str]: ...


# Verb frames with a thing as object ("Somebody ----s something", "... something PP", ...).
OBJECT_FRAMES: Final = frozenset({5, 8, 11, 13, 14, 15, 16, 19, 21, 31})
NEAR_SENSE_LENGTH: Final = 4
_GENERIC_NOUNS: Final = frozenset(
    [
        "piece",
        "part",
        "thing",
        "object",
        "item",
        "article",
        "material",
        "matter",
        "stuff",
        "unit",
        "element",
        "whole",
        "body",
        "instrumentality",
        "artifact",
    ]
)  # near senses of a lemma: path length <= 4 (similarity >= 0.2)


class Via(StrEnum):
    """How a word was resolved to senses."""

    LEMMA = "lemma"  # the word is a WordNet lemma
    INFLECTION = "inflection"  # a base form of it is (morphy: "berries" -> berry)
    COMPOUND = "compound"  # a multiword lemma with the same head ("cleaning agent")
    HEAD = "head"  # only the head of the phrase is known ("green apple" -> apple)
    UNKNOWN = "unknown"


@dataclass(frozen=True, slots=True)
class Evidence:
    """A synset that affords a verb: its instances are the verb's objects or instruments."""

    synset: str
    role: Role
    source: str  # wordnet:derivation | wordnet:gloss
    weight: float


@dataclass(frozen=True, slots=True)
class WordEntry:
    """A resolved word, as stored in ``ontology_words``.

    Attributes:
        key: the cleaned word (``solid_food``).
        pos: ``n`` or ``v``.
        senses: synsets, most frequent first.
        via: how the senses were found.
        form: the lemma the senses belong to (``berry`` for "berries").
        backoff: hypernym levels above the senses (level 1 first), each with near senses.
        compounds: first senses of compound lemmas containing the word.
        affords: for verbs, the synsets whose instances afford the verb.
        verbs: for verbs, the lemmas matched against noun glosses, with weights.
    """

    key: str
    pos: str
    senses: tuple[str, ...]
    via: Via
    form: str = ""
    backoff: tuple[tuple[str, ...], ...] = ()
    compounds: tuple[str, ...] = ()
    affords: tuple[Evidence, ...] = ()
    verbs: tuple[tuple[str, float], ...] = ()

    @property
    def doc_id(self) -> str:
        return entry_id(self.key, self.pos)

    def to_doc(self) -> dict[str, Any]:
        return {
            "_id": self.doc_id,
            "key": self.key,
            "pos": self.pos,
            "senses": list(self.senses),
            "via": self.via.value,
            "form": self.form,
            # No nested arrays (FerretDB rejects them): lists of objects.
            "backoff": [
                {"level": i, "synsets": list(level)} for i, level in enumerate(self.backoff, 1)
            ],
            "compounds": list(self.compounds),
            "affords": [
                {"synset": e.synset, "role": e.role.value, "source": e.source, "weight": e.weight}
                for e in self.affords
            ],
            "verbs": [{"verb": v, "weight": w} for v, w in self.verbs],
        }

    @classmethod
    def from_doc(cls, doc: dict[str, Any]) -> WordEntry:
        """Raises: KeyError, ValueError, TypeError on a malformed document."""
        return cls(
            key=str(doc["key"]),
            pos=str(doc["pos"]),
            senses=tuple(str(s) for s in doc.get("senses", ())),
            via=Via(doc.get("via", Via.LEMMA.value)),
            form=str(doc.get("form", "")),
            backoff=tuple(
                tuple(str(s) for s in level["synsets"]) for level in doc.get("backoff", ())
            ),
            compounds=tuple(str(s) for s in doc.get("compounds", ())),
            affords=tuple(
                Evidence(str(e["synset"]), Role(e["role"]), str(e["source"]), float(e["weight"]))
                for e in doc.get("affords", ())
            ),
            verbs=tuple((str(v["verb"]), float(v["weight"])) for v in doc.get("verbs", ())),
        )


def entry_id(key: str, pos: str) -> str:
    return f"{pos}:{key}"


@dataclass(frozen=True, slots=True)
class SearchLimits:
    """Bounds of one Search."""

    max_senses: int = 8
    max_verb_senses: int = 4
    max_hyponyms: int = 200
    max_compounds: int = 12
    backoff_levels: int = 2
    min_backoff_depth: int = 4


class _Collector:
    def __init__(self, wn: WordSource, known: Container[str]) -> None:
        self.wn = wn
        self.known = known
        self.records: dict[str, SynsetRecord] = {}

    def get(self, name: str) -> SynsetRecord:
        record = self.records.get(name)
        if record is None:
            record = self.wn.record(name)
            self.records[name] = record
        return record

    def need(self, name: str, *, ancestors: bool = True) -> SynsetRecord:
        record = self.get(name)
        if ancestors:
            for path in record.paths:
                for node in path:
                    if node not in self.records and node not in self.known:
                        self.get(node)
        return record


def _shares_stem(a: str, b: str, size: int = 4) -> bool:
    return len(a) >= size and len(b) >= size and a[:size] == b[:size]


def _resolve(
    wn: WordSource, key: str, pos: str, limits: SearchLimits
) -> tuple[list[str], Via, str]:
    senses = wn.senses(key, pos)
    if senses:
        if wn.is_lemma(key, pos):
            return senses[: limits.max_senses], Via.LEMMA, key
        forms = wn.base_forms(key, pos)
        return senses[: limits.max_senses], Via.INFLECTION, forms[0] if forms else key
    tokens = key.split("_")
    if len(tokens) < 2:
        return [], Via.UNKNOWN, key
    heads = wn.base_forms(tokens[-1], pos) or [tokens[-1]]
    for head in heads:
        for lemma in wn.compounds(head, pos):
            parts = lemma.split("_")
            if parts[-1] != head or len(parts) != len(tokens):
                continue
            if all(_shares_stem(a, b) for a, b in zip(parts[:-1], tokens[:-1], strict=True)):
                found = wn.senses(lemma, pos)
                if found:
                    return found[: limits.max_senses], Via.COMPOUND, lemma
    for head in heads:
        found = wn.senses(head, pos)
        if found:
            return found[: limits.max_senses], Via.HEAD, head
    return [], Via.UNKNOWN, key


def _near_senses(col: _Collector, record: SynsetRecord) -> list[str]:
    """Other senses of the synset's first lemma that are close in the hierarchy
    (``food.n.01`` "nutrient" and ``food.n.02`` "solid food")."""
    out = []
    for other in col.wn.senses(record.lemma, record.pos):
        if other == record.name:
            continue
        other_record = col.need(other)
        length = path_length(record, other_record)
        if length is not None and length <= NEAR_SENSE_LENGTH:
            out.append(other)
    return out


def search(
    wn: WordSource,
    key: str,
    pos: str,
    limits: SearchLimits,
    known: Container[str] | None = None,
) -> tuple[WordEntry, list[SynsetRecord]]:
    """Resolve ``key`` as a ``pos`` word and collect every record an answer may need.

    ``known`` names synsets the caller already has (their records are not rebuilt).

    Raises:
        WordNetUnavailableError: WordNet is missing.
    """
    col = _Collector(wn, known if known is not None else ())
    senses, via, form = _resolve(wn, key, pos, limits)
    for sense in senses:
        col.need(sense)
    backoff: list[tuple[str, ...]] = []
    compounds: list[str] = []
    affords: list[Evidence] = []
    verbs: list[tuple[str, float]] = []
    if pos == "n" and senses:
        level = list(senses)
        for _ in range(limits.backoff_levels):
            up: list[str] = []
            for name in level:
                for hypernym in col.need(name).hypernyms:
                    record = col.need(hypernym)
                    if record.depth < limits.min_backoff_depth or hypernym in up:
                        continue
                    up.append(hypernym)
                    up.extend(n for n in _near_senses(col, record) if n not in up)
            if not up:
                break
            backoff.append(tuple(up))
            level = up
    if pos == "n" and via in (Via.LEMMA, Via.INFLECTION, Via.UNKNOWN) and "_" not in form:
        # Compounds with the word as modifier name what it is short for ("dairy" ->
        # dairy_product); those with it as head are hyponyms, which subsumption covers.
        for lemma in wn.compounds(form, "n"):
            if not lemma.startswith(form + "_"):
                continue
            found = wn.senses(lemma, "n")
            if found and found[0] not in compounds and found[0] not in senses:
                compounds.append(found[0])
                col.need(found[0])
            if len(compounds) >= limits.max_compounds:
                break
    if pos == "v":
        affords, verbs = _verb_evidence(col, form, senses, limits)
    for sense in senses:
        for hyponym in wn.hyponym_closure(sense, limits.max_hyponyms):
            col.need(hyponym, ancestors=False)
    entry = WordEntry(
        key=key,
        pos=pos,
        senses=tuple(senses),
        via=via,
        form=form,
        backoff=tuple(backoff),
        compounds=tuple(compounds),
        affords=tuple(affords),
        verbs=tuple(verbs),
    )
    return entry, list(col.records.values())


def _verb_evidence(
    col: _Collector, form: str, senses: list[str], limits: SearchLimits
) -> tuple[list[Evidence], list[tuple[str, float]]]:
    """Objects and instruments of a verb from WordNet links.

    Derivational links ("drink" -> beverage, "cut" -> cutter "a cutting implement",
    "clean" -> cleansing agent) weigh 1.0; nouns of the gloss ("eat": "take in *solid
    food*"). Senses weigh less by rank; a sense without an object frame (WordNet verb
    frames: "Somebody ----s" vs "Somebody ----s something") weighs 0.6 of a transitive one.
    """
    best: dict[tuple[str, Role], Evidence] = {}
    verbs: dict[str, float] = {form: 1.0}
    for rank, sense in enumerate(senses[: limits.max_verb_senses]):
        record = col.need(sense)
        sense_weight = 1.0 / (1.0 + 0.25 * rank)
        if not OBJECT_FRAMES.intersection(record.frames):
            sense_weight *= 0.6
        if rank < 2:
            for lemma in record.lemmas:
                if "_" not in lemma and lemma not in verbs:
                    verbs[lemma] = 0.8 * sense_weight
        links = [(d, "wordnet:derivation") for d in record.derivations] + [
            (g, "wordnet:gloss") for g in record.gloss_nouns
        ]
        for name, source in links:
            if ".n." not in name:
                continue
            target = col.need(name)
            if target.lexname not in CONCRETE_LEXNAMES:
                continue
            role = role_of_lexname(target.lexname)
            if source == "wordnet:derivation":
                weight = 1.0
            else:
                # A gloss names objects precisely ("take in solid food") but instruments
                # vaguely ("move an implement through"): trust the latter less.
                if target.lemma in _GENERIC_NOUNS:
                    continue
                weight = 0.8 if role is Role.OBJECT else 0.5
            evidence = Evidence(name, role, source, round(weight * sense_weight, 4))
            old = best.get((name, role))
            if old is None or old.weight < evidence.weight:
                best[(name, role)] = evidence
    ranked = sorted(best.values(), key=lambda e: (-e.weight, e.synset))
    return ranked, sorted(verbs.items(), key=lambda kv: (-kv[1], kv[0]))

"""The lexicon: all of WordNet 3.0 compiled into memory, so that no request needs NLTK.

NLTK reads a synset from its data file the first time it is asked for (a seek and a parse,
about 90 µs here) and a :class:`~semantic.concepts.SynsetRecord` needs dozens of them (its
hypernym paths, hyponyms, derivations, the words of its gloss). A word's first *Search*
reaches 200-500 synsets, so the first request for a word took 0.1-3 s (issue 12). The
lexicon holds every synset once, as compact columns indexed by an integer id, and builds a
record from them in microseconds; the sense index and the exception lists make it answer
the lookups of a Search (:class:`semantic.resolve.WordSource`) exactly as NLTK does.

It is compiled once from NLTK (:func:`compile_lexicon`, about 20 s) and cached as one JSON
file beside the other generated data (:mod:`semantic.lexicon_cache`). Compiling checks that
every record it rebuilds equals the one NLTK gave, so answers cannot drift from NLTK's.
"""

from __future__ import annotations

import gc
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any, Final

import orjson

from semantic.concepts import GlossVerb, Role, SynsetRecord
from semantic.errors import LexiconError

FORMAT: Final = 1
POS_TAGS: Final = ("n", "v", "a", "s", "r")

# NLTK 3.9 ``WordNetCorpusReader.MORPHOLOGICAL_SUBSTITUTIONS`` (the rules of WordNet's
# morphy(7WN)), copied so that base forms are found without NLTK; tests compare the two.
MORPHOLOGICAL_SUBSTITUTIONS: Final[Mapping[str, tuple[tuple[str, str], ...]]] = {
    "n": (
        ("s", ""),
        ("ses", "s"),
        ("ves", "f"),
        ("xes", "x"),
        ("zes", "z"),
        ("ches", "ch"),
        ("shes", "sh"),
        ("men", "man"),
        ("ies", "y"),
    ),
    "v": (
        ("s", ""),
        ("ies", "y"),
        ("es", "e"),
        ("es", ""),
        ("ed", "e"),
        ("ed", ""),
        ("ing", "e"),
        ("ing", ""),
    ),
    "a": (("er", ""), ("est", ""), ("er", "e"), ("est", "e")),
    "s": (("er", ""), ("est", ""), ("er", "e"), ("est", "e")),
    "r": (),
}


@dataclass(frozen=True, slots=True)
class LexiconData:
    """The columns of a lexicon, one entry per synset id (the JSON file's content).

    Attributes:
        names: synset names (``food.n.02``); the id is the position.
        pos: one part-of-speech letter per synset (``n v a s r``).
        lemmas, definitions, depth, frames: as in :class:`SynsetRecord`.
        lexnames: the lexicographer file names; ``lexname`` indexes them per synset.
        hypernyms, hyponyms, derivations, gloss_nouns: ids, in NLTK's order.
        gloss_verbs: per synset ``[verb, role, verb, role, ...]``.
        index: ``pos -> lemma -> ids`` in sense order (NLTK's ``_lemma_pos_offset_map``).
        exceptions: ``pos -> form -> base forms`` (WordNet's ``*.exc`` lists).
    """

    names: list[str]
    pos: str
    lemmas: list[list[str]]
    definitions: list[str]
    lexnames: list[str]
    lexname: list[int]
    hypernyms: list[list[int]]
    hyponyms: list[list[int]]
    depth: list[int]
    derivations: list[list[int]]
    frames: list[list[int]]
    gloss_nouns: list[list[int]]
    gloss_verbs: list[list[str]]
    index: dict[str, dict[str, list[int]]]
    exceptions: dict[str, dict[str, list[str]]]

    def __post_init__(self) -> None:
        n = len(self.names)
        columns = (
            self.lemmas, self.definitions, self.lexname, self.hypernyms, self.hyponyms,
            self.depth, self.derivations, self.frames, self.gloss_nouns, self.gloss_verbs,
        )  # fmt: skip
        if len(self.pos) != n or any(len(c) != n for c in columns):
            raise LexiconError("lexicon columns of different lengths")


class Lexicon:
    """WordNet 3.0 in memory: the lookups of a Search and the records of synsets.

    Every method is pure memory. ``lookups`` counts the word-level lookups (senses, base
    forms, compounds, hyponym walks) and ``records_built`` the records made from the
    columns (each at most once: they are kept), which is how tests show what a request
    costs. Unknown words give empty lists; unknown synset names raise :class:`KeyError`.
    """

    def __init__(self, data: LexiconData, key: str = "") -> None:
        self.data = data
        self.key = key
        self.lookups = 0
        self.records_built = 0
        self._ids = {name: i for i, name in enumerate(data.names)}
        self._records: dict[int, SynsetRecord] = {}
        self._paths: dict[int, tuple[tuple[int, ...], ...]] = {}
        self._compounds: dict[str, dict[str, tuple[str, ...]]] = {}
        for pos in ("n", "v"):  # built now (0.1 s) rather than in some word's first request
            self._compound_table(pos)

    def __len__(self) -> int:
        return len(self.data.names)

    def forget(self) -> None:
        """Drop the records and paths made so far (a benchmark's first use, as after a
        start); counters are kept."""
        self._records.clear()
        self._paths.clear()

    # -- the lookups of a Search (same results as semantic.wordnet.WordNet) ---------------

    def senses(self, word: str, pos: str) -> list[str]:
        """Synset names of ``word`` (lemma or inflected form), most frequent sense first:
        NLTK's ``synsets(word, pos)``."""
        self.lookups += 1
        index = self.data.index.get(pos, {})
        out: list[str] = []
        for form in self._morphy(word.lower(), pos):
            for i in index.get(form, ()):
                name = self.data.names[i]
                if name not in out:
                    out.append(name)
        return out

    def base_forms(self, word: str, pos: str) -> list[str]:
        """Base forms of ``word`` that are lemmas (NLTK's ``_morphy``)."""
        self.lookups += 1
        return list(dict.fromkeys(self._morphy(word, pos)))

    def is_lemma(self, word: str, pos: str | None = None) -> bool:
        self.lookups += 1
        if pos is None:
            return any(word in self.data.index.get(p, {}) for p in POS_TAGS)
        return word in self.data.index.get(pos, {})

    def compounds(self, token: str, pos: str = "n") -> list[str]:
        """Multiword lemmas that contain ``token`` as a word (``dairy`` -> dairy_product)."""
        self.lookups += 1
        return list(self._compound_table(pos).get(token, ()))

    def exists(self, name: str) -> bool:
        """Whether ``name`` is a synset name of WordNet 3.0 (as NLTK's ``synset`` reads it)."""
        return self._id(name) is not None

    def record(self, name: str) -> SynsetRecord:
        """The record of synset ``name``.

        Raises:
            KeyError: ``name`` is not a WordNet synset.
        """
        i = self._id(name)
        if i is None:
            raise KeyError(name)
        return self._record(i)

    def hyponym_closure(self, name: str, limit: int) -> list[str]:
        """Hyponyms (troponyms) of ``name`` breadth first, at most ``limit`` of them.

        Raises:
            KeyError: ``name`` is not a WordNet synset.
        """
        self.lookups += 1
        start = self._id(name)
        if start is None:
            raise KeyError(name)
        names, hyponyms = self.data.names, self.data.hyponyms
        seen = {start}
        queue = [start]
        out: list[str] = []
        while queue and len(out) < limit:
            nxt = []
            for i in queue:
                for child in hyponyms[i]:
                    if child not in seen:
                        seen.add(child)
                        out.append(names[child])
                        nxt.append(child)
                        if len(out) >= limit:
                            return out
            queue = nxt
        return out

    # -- internals ---------------------------------------------------------------------------

    def _compound_table(self, pos: str) -> dict[str, tuple[str, ...]]:
        table = self._compounds.get(pos)
        if table is None:
            grouped: dict[str, list[str]] = {}
            for lemma in self.data.index.get(pos, {}):
                if "_" in lemma:
                    for part in set(lemma.split("_")):
                        grouped.setdefault(part, []).append(lemma)
            table = {k: tuple(sorted(v)) for k, v in grouped.items()}
            self._compounds[pos] = table
        return table

    def _id(self, name: str) -> int | None:
        found = self._ids.get(name)
        if found is not None:
            return found
        # NLTK's ``synset(name)`` also reads "Food.N.2" or "domestic_dog.n.01" (a lemma's
        # n-th sense); the canonical name of what it finds may differ from the one asked.
        try:
            lemma, pos, number = name.lower().rsplit(".", 2)
            k = int(number) - 1
        except ValueError:
            return None
        ids = self.data.index.get(pos, {}).get(lemma, [])
        return ids[k] if 0 <= k < len(ids) else None

    def _morphy(self, form: str, pos: str) -> list[str]:
        """NLTK 3.9 ``WordNetCorpusReader._morphy``: the form itself and the results of
        one pass of the substitution rules (or its exception-list entry), kept when they
        are lemmas of ``pos``, in that order."""
        index = self.data.index.get(pos, {})
        exceptions = self.data.exceptions.get(pos, {})
        if form in exceptions:
            forms = exceptions[form]
        else:
            forms = [
                form[: -len(old)] + new
                for old, new in MORPHOLOGICAL_SUBSTITUTIONS.get(pos, ())
                if form.endswith(old)
            ]
        out: list[str] = []
        for candidate in [form, *forms]:
            if candidate in index and candidate not in out:
                out.append(candidate)
        return out

    def _path_ids(self, i: int) -> tuple[tuple[int, ...], ...]:
        """NLTK's ``hypernym_paths``: root first, over hypernyms then instance hypernyms."""
        cached = self._paths.get(i)
        if cached is not None:
            return cached
        parents = self.data.hypernyms[i]
        if not parents:
            paths: tuple[tuple[int, ...], ...] = ((i,),)
        else:
            paths = tuple((*p, i) for h in parents for p in self._path_ids(h))
        self._paths[i] = paths
        return paths

    def _record(self, i: int) -> SynsetRecord:
        cached = self._records.get(i)
        if cached is None:
            cached = self.build_record(i)
            self._records[i] = cached
            self.records_built += 1
        return cached

    def build_record(self, i: int) -> SynsetRecord:
        """The record of synset id ``i``, built afresh from the columns (not kept)."""
        d = self.data
        names = d.names
        verbs = d.gloss_verbs[i]
        return SynsetRecord(
            name=names[i],
            pos="a" if d.pos[i] == "s" else d.pos[i],
            lemmas=tuple(d.lemmas[i]),
            definition=d.definitions[i],
            lexname=d.lexnames[d.lexname[i]],
            hypernyms=tuple(names[h] for h in d.hypernyms[i]),
            hyponyms=tuple(names[h] for h in d.hyponyms[i]),
            paths=tuple(tuple(names[n] for n in p) for p in self._path_ids(i)),
            depth=d.depth[i],
            derivations=tuple(names[x] for x in d.derivations[i]),
            frames=tuple(d.frames[i]),
            gloss_nouns=tuple(names[x] for x in d.gloss_nouns[i]),
            gloss_verbs=tuple(
                GlossVerb(verbs[k], Role(verbs[k + 1])) for k in range(0, len(verbs), 2)
            ),
        )

    # -- the file form -----------------------------------------------------------------------

    def to_bytes(self) -> bytes:
        """The JSON document of the lexicon (see :meth:`from_bytes`)."""
        body = {f.name: getattr(self.data, f.name) for f in fields(LexiconData)}
        return orjson.dumps({"format": FORMAT, "key": self.key, **body})

    @classmethod
    def from_bytes(cls, raw: bytes) -> Lexicon:
        """Read a lexicon written by :meth:`to_bytes`.

        Raises:
            LexiconError: not a lexicon of this format (corrupt, truncated, older).
        """
        # A million small lists: the cyclic collector would rescan them while they are
        # made (doubling the time); none of them can be part of a cycle.
        enabled = gc.isenabled()
        gc.disable()
        try:
            doc = orjson.loads(raw)
        except orjson.JSONDecodeError as exc:
            raise LexiconError(f"not a lexicon file: {exc}") from exc
        finally:
            if enabled:
                gc.enable()
        if not isinstance(doc, dict) or doc.get("format") != FORMAT:
            got = doc.get("format") if isinstance(doc, dict) else type(doc).__name__
            raise LexiconError(f"lexicon format {got!r}, expected {FORMAT}")
        try:
            data = LexiconData(**{f.name: doc[f.name] for f in fields(LexiconData)})
        except (KeyError, TypeError) as exc:
            raise LexiconError(f"malformed lexicon: {exc}") from exc
        return cls(data, key=str(doc.get("key", "")))


def compile_lexicon(
    records: Iterable[SynsetRecord],
    sense_index: Mapping[str, Mapping[str, Sequence[str]]],
    exceptions: Mapping[str, Mapping[str, Sequence[str]]],
    *,
    key: str = "",
    progress: Callable[[int], None] | None = None,
) -> Lexicon:
    """Compile records (``WordNet.all_records()``), the sense index and the exception
    lists into a lexicon, then check that it rebuilds every record exactly. ``progress``
    is called with the number of records read so far.

    Raises:
        LexiconError: a record refers to a synset that is not among ``records``, or a
            rebuilt record differs from the original.
    """
    originals: list[SynsetRecord] = []
    for record in records:
        originals.append(record)
        if progress is not None and len(originals) % 1024 == 0:
            progress(len(originals))
    ids = {r.name: i for i, r in enumerate(originals)}
    lexnames: dict[str, int] = {}

    def to_ids(names: Iterable[str], what: str, owner: str) -> list[int]:
        try:
            return [ids[n] for n in names]
        except KeyError as exc:
            raise LexiconError(f"{owner}: {what} {exc} is not a synset of the corpus") from exc

    data = LexiconData(
        names=[r.name for r in originals],
        # The name keeps the satellite letter ("s") that the record folds into "a".
        pos="".join(r.name.rsplit(".", 2)[1] for r in originals),
        lemmas=[list(r.lemmas) for r in originals],
        definitions=[r.definition for r in originals],
        lexname=[lexnames.setdefault(r.lexname, len(lexnames)) for r in originals],
        lexnames=[],
        hypernyms=[to_ids(r.hypernyms, "hypernym", r.name) for r in originals],
        hyponyms=[to_ids(r.hyponyms, "hyponym", r.name) for r in originals],
        depth=[r.depth for r in originals],
        derivations=[to_ids(r.derivations, "derivation", r.name) for r in originals],
        frames=[list(r.frames) for r in originals],
        gloss_nouns=[to_ids(r.gloss_nouns, "gloss noun", r.name) for r in originals],
        gloss_verbs=[[x for g in r.gloss_verbs for x in (g.verb, g.role.value)] for r in originals],
        index={
            pos: {lemma: to_ids(names, "sense", lemma) for lemma, names in by_lemma.items()}
            for pos, by_lemma in sense_index.items()
        },
        exceptions={pos: {k: list(v) for k, v in m.items()} for pos, m in exceptions.items()},
    )
    data.lexnames.extend(sorted(lexnames, key=lexnames.__getitem__))
    lexicon = Lexicon(data, key=key)
    for i, original in enumerate(originals):
        if lexicon.build_record(i) != original:
            raise LexiconError(f"the lexicon rebuilds {original.name} differently from NLTK")
    lexicon._paths.clear()  # built for the check only: keep memory for what is asked
    return lexicon


def column_sizes(lexicon: Lexicon) -> dict[str, Any]:
    """Entry counts of the lexicon (for diagnostics and the docs)."""
    d = lexicon.data
    return {
        "synsets": len(d.names),
        "lemmas": {pos: len(v) for pos, v in d.index.items()},
        "exceptions": {pos: len(v) for pos, v in d.exceptions.items()},
    }

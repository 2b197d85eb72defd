"""``/semantic/similarity`` and ``/semantic/ancestor``: how words relate in WordNet.

Over the ontology's records (Eq. 6.1 shortest-path similarity between the closest senses of
two words; the lowest common ancestor of several, choosing the senses that share the
deepest one). Words are resolved as for requests (memory, the lexicon, then the fallbacks of
:class:`~semantic.ontology.Ontology`); synset names are read as such.
"""

from __future__ import annotations

from typing import Final

from semantic.answers import AncestorResult, SimilarityResult
from semantic.concepts import Concept, SynsetRecord
from semantic.errors import InvalidRequest
from semantic.ontology import Ontology
from semantic.similarity import Depths, lowest_common_ancestors, path_length, path_similarity
from semantic.text import Rejection, clean_word, looks_like_synset

MAX_WORDS: Final = 16


async def senses_of(
    ontology: Ontology, value: object, field_name: str
) -> tuple[list[SynsetRecord], str]:
    """Senses of a word or synset name (noun senses, then verb senses); a reason if none.

    Raises:
        WordNetUnavailableError: a Search was needed and there is no WordNet.
    """
    if isinstance(value, str) and looks_like_synset(value.strip()):
        name = value.strip()
        try:
            await ontology.ensure([name])
        except KeyError:
            return [], f"{field_name}: {name!r} is not a WordNet 3.0 synset"
        record = ontology.record(name)
        return ([record] if record is not None else []), ""
    cleaned = clean_word(value, field=field_name)
    if isinstance(cleaned, Rejection):
        return [], cleaned.reason
    senses: list[SynsetRecord] = []
    for pos in ("n", "v"):
        entry = await ontology.word(cleaned.key, pos)
        senses.extend(r for s in entry.senses if (r := ontology.record(s)) is not None)
    if senses:
        return senses, ""
    return [], f"{field_name}: unknown word {cleaned.text!r} (not in WordNet 3.0)"


async def similarity(ontology: Ontology, a: object, b: object) -> SimilarityResult:
    """Eq. 6.1 between the closest senses of ``a`` and ``b`` (words or synset names).

    Raises:
        WordNetUnavailableError: a Search was needed and there is no WordNet.
    """
    left, why_a = await senses_of(ontology, a, "a")
    right, why_b = await senses_of(ontology, b, "b")
    shown_a = a if isinstance(a, str) else repr(a)
    shown_b = b if isinstance(b, str) else repr(b)
    if not left or not right:
        reason = "; ".join(x for x in (why_a, why_b) if x)
        return SimilarityResult(shown_a, shown_b, 0.0, None, None, None, None, reason)
    best = None
    for x in left:
        for y in right:
            length = path_length(x, y)
            if length is None:
                continue
            if best is None or length < best[2]:
                best = (x, y, length)
    if best is None:
        return SimilarityResult(
            shown_a,
            shown_b,
            0.0,
            None,
            Concept.of(left[0]),
            Concept.of(right[0]),
            None,
            "the words are of different parts of speech: no is-a path joins them",
        )
    x, y, length = best
    lcas = lowest_common_ancestors([x, y], Depths(ontology.records))
    await ontology.ensure(lcas[:1], ancestors=False)
    lcs = ontology.record(lcas[0]) if lcas else None
    return SimilarityResult(
        shown_a,
        shown_b,
        round(path_similarity(x, y), 6),
        length,
        Concept.of(x),
        Concept.of(y),
        Concept.of(lcs) if lcs is not None else None,
    )


async def ancestor(ontology: Ontology, words: object) -> AncestorResult:
    """The lowest common ancestor of words or synset names (the senses that share the
    deepest one are chosen).

    Raises:
        InvalidRequest: ``words`` is not a list.
        WordNetUnavailableError: a Search was needed and there is no WordNet.
    """
    if isinstance(words, str):
        words = [words]
    if not isinstance(words, list | tuple):
        raise InvalidRequest(f"words must be a list of strings, got {type(words).__name__}")
    shown = tuple(w if isinstance(w, str) else repr(w) for w in words)
    if not words:
        return AncestorResult(shown, None, (), None, "give at least one word")
    if len(words) > MAX_WORDS:
        return AncestorResult(shown, None, (), None, f"at most {MAX_WORDS} words")
    sense_lists = []
    for i, word in enumerate(words):
        senses, why = await senses_of(ontology, word, f"words[{i}]")
        if not senses:
            return AncestorResult(shown, None, (), None, why)
        nouns = [x for x in senses if x.pos == "n"]
        sense_lists.append((nouns or senses)[:4])
    depth_of = Depths(ontology.records)

    def closeness(chosen: list[SynsetRecord]) -> tuple[int, int, str] | None:
        lcas = lowest_common_ancestors(chosen, depth_of)
        if not lcas:
            return None
        dist = [c.distances()[lcas[0]] for c in chosen]
        return (max(dist), sum(dist), lcas[0])

    best: tuple[tuple[int, int, str], list[SynsetRecord]] | None = None
    for first in sense_lists[0]:
        chosen = [first]
        for options in sense_lists[1:]:
            scored = [(k, i, o) for i, o in enumerate(options) if (k := closeness([*chosen, o]))]
            if not scored:
                break
            scored.sort(key=lambda t: (t[0][0], t[0][1], t[1]))
            chosen.append(scored[0][2])
        if len(chosen) != len(sense_lists):
            continue
        key = closeness(chosen)
        if key is not None and (best is None or key[:2] < best[0][:2]):
            best = (key, chosen)
    if best is None:
        return AncestorResult(
            shown, None, (), None, "no common ancestor (different parts of speech)"
        )
    (_, _, name), chosen = best
    depth = depth_of.get(name)
    await ontology.ensure([name], ancestors=False)
    record = ontology.record(name)
    return AncestorResult(
        shown,
        Concept.of(record) if record is not None else None,
        tuple(Concept.of(c) for c in chosen),
        depth,
    )

"""Query mixes of the semantic benchmarks: distinct requests drawn from all of WordNet.

Users ask for words, not for the 128 categories of the grocery space: a mix here is
``count`` requests whose words are distinct lemmas of the NLTK WordNet corpus (nouns, verbs
and noun + verb pairs, drawn with a fixed seed from every lemma, so mostly words no
category is named by), each with a limit from :data:`LIMITS`. The first time a server sees
such a request is a first use of its word.

``bench.wsload`` workers are separate processes: :func:`mix_request` reads the mix from the
JSON file named by ``$BENCH_SEMANTIC_MIX`` (written by :func:`share_mix`).
"""

from __future__ import annotations

import json
import os
import random
from collections.abc import Mapping, Sequence
from functools import cache
from pathlib import Path
from typing import Any, Final

LIMITS: Final = (1, 3, 10, 40)
MIX_ENV: Final = "BENCH_SEMANTIC_MIX"
MAX_CLIENTS: Final = 16  # clients interleave over the mix: distinct calls for up to 16


def wordnet_mix(
    count: int, *, seed: int = 0, verbs: float = 0.25, pairs: float = 0.1
) -> list[dict[str, Any]]:
    """``count`` requests (``{noun?, verb?, limit}``) over distinct WordNet words.

    Raises:
        WordNetUnavailableError: no WordNet corpus.
        LexiconError: the lexicon cannot be read or compiled.
    """
    from semantic.lexicon_cache import load_lexicon
    from semantic.wordnet import WordNet

    lexicon = load_lexicon(WordNet())
    rng = random.Random(seed)
    n_pairs = round(count * pairs)
    n_verbs = round(count * verbs)
    n_nouns = count - n_pairs - n_verbs
    nouns = rng.sample(sorted(lexicon.data.index["n"]), n_nouns + n_pairs)
    verb_words = rng.sample(sorted(lexicon.data.index["v"]), n_verbs + n_pairs)
    mix: list[dict[str, Any]] = [{"noun": w} for w in nouns[:n_nouns]]
    mix += [{"verb": w} for w in verb_words[:n_verbs]]
    mix += [
        {"noun": n, "verb": v} for n, v in zip(nouns[n_nouns:], verb_words[n_verbs:], strict=True)
    ]
    rng.shuffle(mix)
    for k, request in enumerate(mix):
        request["limit"] = LIMITS[k % len(LIMITS)]
    return mix


def share_mix(mix: Sequence[Mapping[str, Any]], path: Path) -> None:
    """Write ``mix`` for :func:`mix_request` in load-generator workers."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(list(mix)))
    os.environ[MIX_ENV] = str(path)


@cache
def _shared(path: str) -> list[dict[str, Any]]:
    loaded: list[dict[str, Any]] = json.loads(Path(path).read_text())
    return loaded


def mix_request(client: int, n: int) -> dict[str, Any]:
    """The n-th ``/semantic/request`` call of a client (``bench.wsload`` factory). Clients
    interleave over the shared mix, so no two calls repeat a request until the mix is used
    up: a mix longer than the calls made is all first uses, a shorter one cycles."""
    mix = _shared(os.environ[MIX_ENV])
    args = mix[(n * MAX_CLIENTS + client) % len(mix)]
    return {"op": "call_service", "service": "/semantic/request", "args": args}


def percentile(values: Sequence[float], q: float) -> float:
    """The ``q``-th percentile (0-100) by nearest rank of the sorted values."""
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(q / 100 * (len(ordered) - 1))))]

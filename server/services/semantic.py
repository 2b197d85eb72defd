"""The ``/semantic/*`` services and their REST mirrors, over :class:`semantic.SemanticLayer`.

The layer answers user-input problems (unknown, empty, huge, non-string or foreign words)
as ``answer_type: none`` with a reason; only malformed calls (unknown argument names, a
``limit`` that is not an integer) fail with ``result: false``.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

from fastapi import APIRouter, Body, Request

from semantic.errors import InvalidRequest, OntologyStoreError, WordNetUnavailableError
from semantic.layer import SemanticLayer
from server import errors
from server.args import check_keys
from server.rosbridge.hub import Hub
from server.runtime import Runtime

log = logging.getLogger(__name__)

errors.register(InvalidRequest, 422)
errors.register(WordNetUnavailableError, 503)
errors.register(OntologyStoreError, 503)

REQUEST_ARGS = frozenset({"noun", "verb", "limit"})


class SemanticServices:
    """The semantic op family: one handler per service, registered on a :class:`Hub`."""

    def __init__(self, layer: SemanticLayer) -> None:
        self.layer = layer
        # Answers by their arguments, valid while the working set is unchanged: a dialogue
        # manager asks the same few questions many times between perception updates.
        self._answers: dict[tuple[Any, ...], tuple[int, dict[str, Any]]] = {}

    def register(self, hub: Hub) -> None:
        hub.register_service("/semantic/request", "semantic_msgs/Request", self.request)
        hub.register_service("/semantic/similarity", "semantic_msgs/Similarity", self.similarity)
        hub.register_service("/semantic/ancestor", "semantic_msgs/Ancestor", self.ancestor)
        hub.register_service("/semantic/affordances", "semantic_msgs/Affordances", self.affordances)

    async def request(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{noun?, verb?, limit?}`` → the answer (see PROTOCOL.md)."""
        check_keys(args, REQUEST_ARGS)
        version = self.layer.store.index.version
        try:
            key: tuple[Any, ...] | None = (args.get("noun"), args.get("verb"), args.get("limit"))
            hit = self._answers.get(key)  # type: ignore[arg-type]
        except TypeError:  # an unhashable argument (a list): answered, not remembered
            key, hit = None, None
        if hit is not None and hit[0] == version:
            return hit[1]
        answer = await self.layer.request(args.get("noun"), args.get("verb"), args.get("limit"))
        values = answer.to_wire()
        if key is not None and self.layer.store.index.version == version:
            if len(self._answers) >= 4096:
                self._answers.clear()
            self._answers[key] = (version, values)
        return values

    async def similarity(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{a, b}`` → ``{score, path_length, ancestor, ...}``."""
        check_keys(args, ("a", "b"))
        return (await self.layer.similarity(args.get("a"), args.get("b"))).to_wire()

    async def ancestor(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{words: [...]}`` → their lowest common ancestor."""
        check_keys(args, ("words",))
        return (await self.layer.ancestor(args.get("words"))).to_wire()

    async def affordances(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{word}`` → objects that afford it, actions and locations of its things."""
        check_keys(args, ("word",))
        return (await self.layer.affordances(args.get("word"))).to_wire()


async def attach(runtime: Runtime) -> None:
    """Start the semantic layer on the runtime's store and register its services.

    Waits until the layer's lexicon is loaded (about 1 s; compiled once on a first start),
    so that the server reports healthy only when any word is answered from memory
    (issue 12). Registers an annotator (seeded and imported anchors get their hypernym
    paths before they are written), a synset resolver (``POST /anchors`` of a new class),
    the warm-up of the per-category state once the anchor space is loaded, and the
    layer's state for ``/health``.
    """
    layer = SemanticLayer(runtime.store)
    await layer.start()
    state = await layer.wait_ready()
    log.info("semantic layer %s", state.value)
    services = SemanticServices(layer)
    services.register(runtime.hub)
    runtime.services["semantic"] = services
    runtime.annotators.append(layer.annotate)
    runtime.closers.append(layer.close)
    runtime.ready_hooks.append(layer.warm)
    runtime.health["semantic"] = lambda: layer.state.value

    def first_noun_sense(category: str) -> str | None:
        senses = layer.noun_senses(category)
        return senses[0] if senses else None

    runtime.resolvers.append(first_noun_sense)

    def lemmas(synset: str) -> list[tuple[str, int | None]] | None:
        record = layer.ontology.record(synset) if layer.ontology is not None else None
        if record is None:
            return None
        ranked: list[tuple[str, int | None]] = []
        for lemma in record.lemmas:
            # The rank tells a listener's word from a rare reading ("gem" is muffin.n.01
            # only as its 4th sense).
            senses = layer.noun_senses(lemma)
            ranked.append((lemma, senses.index(synset) + 1 if synset in senses else None))
        return ranked

    runtime.lemma_sources.append(lemmas)


router = APIRouter(prefix="/semantic", tags=["semantic"])


def _services(request: Request) -> SemanticServices:
    runtime: Runtime = request.app.state.runtime
    services = runtime.services.get("semantic")
    if not isinstance(services, SemanticServices):
        raise WordNetUnavailableError("the semantic layer is not running")
    return services


@router.get("/request")
async def rest_request(
    request: Request, noun: str | None = None, verb: str | None = None, limit: int | None = None
) -> dict[str, Any]:
    """As the ``/semantic/request`` service."""
    args = {k: v for k, v in (("noun", noun), ("verb", verb), ("limit", limit)) if v is not None}
    return await _services(request).request(args)


@router.get("/similarity")
async def rest_similarity(request: Request, a: str, b: str) -> dict[str, Any]:
    """As the ``/semantic/similarity`` service."""
    return await _services(request).similarity({"a": a, "b": b})


@router.post("/ancestor")
async def rest_ancestor(
    request: Request,
    words: list[str] = Body(embed=True),  # noqa: B008
) -> dict[str, Any]:
    """As the ``/semantic/ancestor`` service (``{"words": [...]}``)."""
    return await _services(request).ancestor({"words": words})


@router.get("/affordances")
async def rest_affordances(request: Request, word: str) -> dict[str, Any]:
    """As the ``/semantic/affordances`` service."""
    return await _services(request).affordances({"word": word})

"""The ``/anchoring/*`` services: find, get, stats, categories, merge.

The reading ones use the store's in-memory index only, so a call costs a few posting-list
lookups and the serialization of the result, whatever the size of the anchor space. They
are plain functions, not coroutines: the hub then answers them inline, without a task per
call. ``merge`` writes, so it is a coroutine.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Final

from anchoring.errors import AnchorNotFoundError
from anchoring.model import normalize_category
from anchoring.store import AnchorQuery, AnchorStore, Field
from server.args import check_keys, opt_bool, opt_int, opt_str, req_str
from server.rosbridge.errors import InvalidArguments
from server.rosbridge.hub import Hub
from server.wire import SummaryCache, anchor_detail

DEFAULT_LIMIT: Final = 100
MAX_LIMIT: Final = 10_000
MAX_MERGE: Final = 100
FIND_ARGS: Final = ("class", "synset", "color", "size", "location", "room", "state", "hypernym")
_FIND_KEYS: Final = frozenset((*FIND_ARGS, "limit", "offset", "counts_by"))
COUNTS_BY: Final = {
    "class": Field.CATEGORY,
    "color": Field.COLOR,
    "size": Field.SIZE,
    "location": Field.LOCATION,
    "room": Field.ROOM,
    "state": Field.STATE,
}


def make_query(
    filters: Mapping[str, str | None], *, limit: int | None, offset: int = 0
) -> AnchorQuery:
    """An :class:`AnchorQuery` from wire filter names (``class``, ``color``, ...).

    Values are normalised the way the store writes them (class, location and room symbols
    lower case with underscores; predicates and synsets lower case).

    Raises:
        InvalidAnchorError: a class, location or room name cannot be a symbol.
    """
    fields: dict[str, str] = {}
    for name, value in filters.items():
        if value:
            fields[_FILTER_FIELDS[name]] = filter_value(name, value)
    return AnchorQuery(**fields, limit=limit, offset=offset)


def filter_value(name: str, value: str) -> str:
    """One filter value as the store writes it (``name`` is a wire filter name).

    Raises:
        InvalidAnchorError: a class, location or room name cannot be a symbol.
    """
    if name in _SYMBOL_FILTERS:
        return normalize_category(value)
    return value.strip().lower()


_SYMBOL_FILTERS: Final = frozenset(("class", "location", "room"))
_FILTER_FIELDS: Final = {name: "category" if name == "class" else name for name in FIND_ARGS}
_MEMO: Final = 4096  # remembered validated queries, and normalised filter values


class AnchoringServices:
    """The anchoring op family: one handler per service, registered on a :class:`Hub`."""

    def __init__(
        self,
        store: AnchorStore,
        summaries: SummaryCache | None = None,
        lemmas: Callable[[str, str], list[tuple[str, int | None]]] | None = None,
    ) -> None:
        self.store = store
        self.summaries = summaries or SummaryCache()
        self.lemmas = lemmas or (lambda synset, category: [(category, None)])
        self._queries: dict[tuple[tuple[str, Any], ...], AnchorQuery] = {}
        self._values: dict[tuple[str, str], str] = {}

    def register(self, hub: Hub) -> None:
        hub.register_service("/anchoring/find", "anchoring_msgs/Find", self.find)
        hub.register_service("/anchoring/get", "anchoring_msgs/Get", self.get)
        hub.register_service("/anchoring/stats", "anchoring_msgs/Stats", self.stats)
        hub.register_service("/anchoring/categories", "anchoring_msgs/Categories", self.categories)
        hub.register_service("/anchoring/merge", "anchoring_msgs/Merge", self.merge)

    def find(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{class?, synset?, color?, size?, location?, room?, state?, hypernym?, limit?,
        offset?, counts_by?}`` → ``{anchors: [...], total, counts?}``, most recently seen
        first; ``counts_by`` (class, color, size, location, room or state) adds the number
        of all matches per value of that field.

        Raises:
            InvalidArguments: unknown or mistyped arguments.
        """
        query = self._query(args)
        index = self.store.index
        anchors, total = index.search(query)
        # Encoded summaries: the reply is JSON (or CBOR made from that JSON) either way.
        summary = self.summaries.encoded
        values: dict[str, Any] = {"anchors": [summary(a) for a in anchors], "total": total}
        counts_by = args.get("counts_by")
        if counts_by:
            if counts_by not in COUNTS_BY:
                raise InvalidArguments(
                    f"'counts_by' must be one of {', '.join(COUNTS_BY)}, got {counts_by!r}"
                )
            values["counts"] = index.facet(query, COUNTS_BY[counts_by])
        return values

    def _query(self, args: Mapping[str, Any]) -> AnchorQuery:
        """The validated query of ``find`` arguments; dialogue managers repeat their
        questions, so validated queries are remembered by their arguments.

        Raises:
            InvalidArguments: unknown or mistyped arguments.
        """
        try:
            key: tuple[tuple[str, Any], ...] | None = tuple(args.items())
            query = self._queries.get(key)  # type: ignore[arg-type]
        except TypeError:  # an unhashable value (a list): not remembered
            key, query = None, None
        if query is not None:
            return query
        check_keys(args, _FIND_KEYS)
        fields: dict[str, str] = {}
        known = self._values
        for name, raw in args.items():
            field_name = _FILTER_FIELDS.get(name)
            if field_name is None:
                continue
            # Filter values come from a small vocabulary: normalise each once.
            value = known.get((name, raw)) if type(raw) is str else None
            if value is None:
                text = opt_str(args, name)
                value = filter_value(name, text) if text else ""
                if type(raw) is str:
                    if len(known) >= _MEMO:
                        known.clear()
                    known[(name, raw)] = value
            if value:
                fields[field_name] = value
        limit = opt_int(args, "limit", default=DEFAULT_LIMIT, low=1, high=MAX_LIMIT)
        offset = opt_int(args, "offset", default=0, low=0, high=10**9) or 0
        query = AnchorQuery(**fields, limit=limit, offset=offset)
        if key is not None:
            if len(self._queries) >= _MEMO:
                self._queries.clear()
            self._queries[key] = query
        return query

    def get(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{symbol, history_limit?, attributes?}`` → ``{anchor: {...with history}}``.

        Old symbols of merged anchors resolve to the anchor they were merged into.

        Raises:
            InvalidArguments: missing or mistyped arguments.
            AnchorNotFoundError: no anchor has that symbol.
        """
        check_keys(args, ("symbol", "history_limit", "attributes"))
        symbol = req_str(args, "symbol")
        history_limit = opt_int(args, "history_limit", default=None, low=0, high=100_000)
        attributes = opt_bool(args, "attributes")
        anchor = self.store.index.get(symbol)
        if anchor is None:
            raise AnchorNotFoundError(symbol)
        return {"anchor": anchor_detail(anchor, history_limit=history_limit, attributes=attributes)}

    async def merge(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{keep, absorbed: [symbol, ...]}`` → ``{anchor: {...}}``: the anchors of
        ``absorbed`` (one object anchored twice, such as the ``successor`` the tracker names
        for a lost anchor) become aliases of ``keep``, which keeps its own attributes; the
        histories are interleaved by time.

        Raises:
            InvalidArguments: missing or mistyped arguments.
            AnchorNotFoundError: a symbol does not exist.
            InvalidAnchorError: ``keep`` is among ``absorbed``.
            StoreUnavailableError: the database is unreachable.
        """
        check_keys(args, ("keep", "absorbed"))
        keep = req_str(args, "keep")
        absorbed = args.get("absorbed")
        if (
            not isinstance(absorbed, list)
            or not 1 <= len(absorbed) <= MAX_MERGE
            or not all(isinstance(a, str) and 0 < len(a) <= 200 for a in absorbed)
        ):
            raise InvalidArguments(
                f"'absorbed' must be a list of 1 to {MAX_MERGE} anchor symbols (strings)"
            )
        merged = await self.store.merge(keep, absorbed)
        return {"anchor": anchor_detail(merged)}

    def stats(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{}`` → counts of anchors by category, colour, size, location, room and state."""
        check_keys(args, ())
        return anchor_stats(self.store)

    def categories(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """``{}`` → ``{categories: [{category, synset, count, lemmas, lemma_ranks}]}``, most
        frequent first; ``lemma_ranks[i]`` is the rank of the synset among the noun senses of
        ``lemmas[i]`` (1 = its first sense, null = unknown)."""
        check_keys(args, ())
        out = []
        for c in self.store.index.categories():
            pairs = self.lemmas(c.synset, c.category)
            out.append(
                {
                    "category": c.category,
                    "synset": c.synset,
                    "count": c.count,
                    "lemmas": [lemma for lemma, _ in pairs],
                    "lemma_ranks": [rank for _, rank in pairs],
                }
            )
        return {"categories": out}


def anchor_stats(store: AnchorStore) -> dict[str, Any]:
    """Counts over the working set, as ``/anchoring/stats`` and ``GET /stats`` give them."""
    index = store.index
    volume = index.volume_statistics()
    return {
        "anchors": len(index),
        "categories": len(index.values(Field.CATEGORY)),
        "by_class": dict(index.values(Field.CATEGORY)),
        "by_color": dict(index.values(Field.COLOR)),
        "by_size": dict(index.values(Field.SIZE)),
        "by_location": dict(index.values(Field.LOCATION)),
        "by_room": dict(index.values(Field.ROOM)),
        "by_state": dict(index.values(Field.STATE)),
        "volume": {
            "count": volume.count,
            "mean": volume.mean,
            "std": volume.std,
            "log_mean": volume.log_mean,
            "log_std": volume.log_std,
        },
        "database": store.config.database,
        "loaded_at": store.loaded_at,
    }

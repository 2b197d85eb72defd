"""The anchor document codec: the typed matching and tracking state as sub-documents."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import bson
import pytest
from pymongo import MongoClient

from anchoring.anchor_state import (
    LostReason,
    MatchState,
    Relation,
    TrackingBelief,
    TrackingHypothesis,
)
from anchoring.model import Anchor, AnchorState
from anchoring.store.codec import decode_anchor, encode_anchor
from tests.anchoring.ferretdb_shapes import dotted_keys, nested_arrays

MATCHING = MatchState(
    n=12,
    classes={"coffee_mug": 0.71, "cup": 0.2},
    synsets={"coffee_mug": "coffee_mug.n.01", "cup": "cup.n.01"},
    colors={"red": 3.4, "pink": 0.5},
    sizes={"small": 3.1},
)
TRACKED = TrackingBelief(
    since=1_700_000_002.4,
    updated=1_700_000_009.8,
    confidence=0.97,
    hypotheses=(
        TrackingHypothesis(Relation.UNDER, "cup-2", 0.71, 0.021, True, (0.1, 0.05, 0.78)),
        TrackingHypothesis(Relation.AT, "", 0.29, 0.03, False, (0.0, 0.0, 0.78)),
    ),
)
LOST = TrackingBelief(
    since=1_700_000_002.4,
    updated=1_700_000_011.0,
    confidence=0.04,
    lost=1_700_000_011.0,
    reason=LostReason.REPLACED,
    successor="mug-2",
)

# The state as documents written before it became typed fields kept it (extra, format v1).
LEGACY_MATCHING = {
    "n": 12,
    "classes": [
        {"c": "coffee_mug", "s": "coffee_mug.n.01", "p": 0.71},
        {"c": "cup", "s": "cup.n.01", "p": 0.2},
    ],
    "colors": [{"k": "red", "w": 3.4}, {"k": "pink", "w": 0.5}],
    "sizes": [{"k": "small", "w": 3.1}],
}
LEGACY_TRACKED = {
    "v": 1,
    "since": 1_700_000_002.4,
    "updated": 1_700_000_009.8,
    "confidence": 0.97,
    "hypotheses": [
        {
            "relation": "under",
            "of": "cup-2",
            "p": 0.71,
            "sigma": 0.021,
            "carried": True,
            "position": {"x": 0.1, "y": 0.05, "z": 0.78},
        },
        {
            "relation": "at",
            "of": "",
            "p": 0.29,
            "sigma": 0.03,
            "carried": False,
            "position": {"x": 0.0, "y": 0.0, "z": 0.78},
        },
    ],
}
LEGACY_LOST = {
    "v": 1,
    "since": 1_700_000_002.4,
    "updated": 1_700_000_011.0,
    "confidence": 0.04,
    "lost": 1_700_000_011.0,
    "reason": "replaced",
    "successor": "mug-2",
    "hypotheses": [],
}

DAMAGED_MATCHING = [
    "garbage",
    ["classes"],
    {"classes": "garbage"},
    {"classes": [{"c": "cup"}]},
    {"classes": [{"c": "cup", "p": "likely"}]},
    {"n": "many"},
    {"colors": [{"k": "red", "w": None}]},
]
DAMAGED_TRACKING = [
    "under the cup",
    {**LEGACY_TRACKED, "v": 99},
    {k: v for k, v in LEGACY_TRACKED.items() if k != "since"},
    {**LEGACY_TRACKED, "hypotheses": [{"relation": "inside", "p": 1.0, "position": {}}]},
    {**LEGACY_TRACKED, "hypotheses": [{"relation": "at", "p": 1.0}]},
    {**LEGACY_TRACKED, "hypotheses": [{"relation": "at", "p": 1.0, "position": [0, 0, 0]}]},
    {**LEGACY_LOST, "reason": "stolen"},
    {**LEGACY_TRACKED, "confidence": "high"},
]


def _bson_round_trip(doc: dict[str, Any]) -> dict[str, Any]:
    return bson.decode(bson.encode(doc))


def _legacy(anchor: Anchor, extra: dict[str, Any]) -> dict[str, Any]:
    """``anchor``'s document as written before the state became typed fields."""
    doc = encode_anchor(anchor, rev=3, updated=anchor.last_seen)
    del doc["matching"], doc["tracking"]
    doc["extra"] = extra
    return doc


@pytest.fixture
def tracked(make_anchor: Callable[..., Anchor]) -> Anchor:
    return make_anchor("coffee_mug-4", state=AnchorState.TRACKED, class_probability=0.6)


@pytest.mark.parametrize(
    ("matching", "tracking"),
    [(MATCHING, TRACKED), (MATCHING, LOST), (MATCHING, None), (None, TRACKED), (None, None)],
)
def test_the_typed_state_survives_the_document(
    tracked: Anchor, matching: MatchState | None, tracking: TrackingBelief | None
) -> None:
    anchor = tracked.replace(matching=matching, tracking=tracking, extra={"source": "test"})
    doc = encode_anchor(anchor, rev=3, updated=anchor.last_seen)
    assert not nested_arrays(doc)  # FerretDB refuses arrays directly inside arrays
    assert not dotted_keys(doc)  # and dots in field names (class symbols have them)
    loaded = decode_anchor(_bson_round_trip(doc))
    assert loaded.matching == matching
    assert loaded.tracking == tracking
    assert loaded.extra == {"source": "test"}
    if matching is not None:  # the order of the classes is kept (the first of equals leads)
        assert loaded.matching is not None
        assert list(loaded.matching.classes) == list(matching.classes)


@pytest.mark.parametrize(
    ("extra", "matching", "tracking"),
    [
        ({"matching": LEGACY_MATCHING, "tracking": LEGACY_TRACKED}, MATCHING, TRACKED),
        ({"matching": LEGACY_MATCHING, "tracking": LEGACY_LOST}, MATCHING, LOST),
        ({"matching": LEGACY_MATCHING}, MATCHING, None),
        ({"tracking": LEGACY_TRACKED}, None, TRACKED),
    ],
)
def test_a_legacy_document_keeps_its_state_in_extra(
    tracked: Anchor,
    extra: dict[str, Any],
    matching: MatchState | None,
    tracking: TrackingBelief | None,
) -> None:
    loaded = decode_anchor(_bson_round_trip(_legacy(tracked, {**extra, "source": "test"})))
    assert loaded.matching == matching
    assert loaded.tracking == tracking
    assert loaded.extra == {"source": "test"}  # anchoring's keys leave the user's data


def test_a_legacy_hypothesis_without_spread_or_carried_gets_the_defaults(tracked: Anchor) -> None:
    hypothesis = {
        "relation": "under",
        "of": "cup-2",
        "p": 1.0,
        "position": {"x": 0, "y": 0, "z": 1},
    }
    raw = {**LEGACY_TRACKED, "hypotheses": [hypothesis]}
    loaded = decode_anchor(_legacy(tracked, {"tracking": raw}))
    assert loaded.tracking is not None
    assert loaded.tracking.hypotheses == (
        TrackingHypothesis(Relation.UNDER, "cup-2", 1.0, 0.05, False, (0.0, 0.0, 1.0)),
    )


def test_the_users_extra_is_not_read_as_state_in_a_current_document(tracked: Anchor) -> None:
    users = {"matching": "blue socks", "tracking": LEGACY_TRACKED}
    doc = encode_anchor(tracked.replace(extra=users), rev=3, updated=tracked.last_seen)
    loaded = decode_anchor(_bson_round_trip(doc))
    assert (loaded.matching, loaded.tracking) == (None, None)
    assert loaded.extra == users


def _damaged(where: str, key: str, raw: Any, anchor: Anchor) -> dict[str, Any]:
    if where == "legacy":
        return _legacy(anchor, {key: raw, "source": "test"})
    doc = encode_anchor(
        anchor.replace(matching=MATCHING, tracking=TRACKED, extra={"source": "test"}),
        rev=3,
        updated=anchor.last_seen,
    )
    doc[key] = raw
    return doc


@pytest.mark.parametrize("where", ["document", "legacy"])
@pytest.mark.parametrize("raw", DAMAGED_MATCHING)
def test_a_damaged_match_state_decodes_to_none_and_falls_back(
    tracked: Anchor, where: str, raw: Any
) -> None:
    loaded = decode_anchor(_damaged(where, "matching", raw, tracked))
    assert loaded.matching is None
    assert loaded.extra == {"source": "test"}
    assert MatchState.of(loaded) == MatchState(
        1, {"coffee_mug": 0.6}, {"coffee_mug": "coffee_mug.n.01"}, {"red": 1.0}, {"small": 1.0}
    )


@pytest.mark.parametrize("where", ["document", "legacy"])
@pytest.mark.parametrize("raw", DAMAGED_TRACKING)
def test_a_damaged_belief_decodes_to_none(tracked: Anchor, where: str, raw: Any) -> None:
    loaded = decode_anchor(_damaged(where, "tracking", raw, tracked))
    assert loaded.tracking is None
    assert loaded.state is AnchorState.TRACKED  # the rest of the anchor loads
    assert loaded.extra == {"source": "test"}


@pytest.fixture
def collection(mongo_uri: str, database_name: str) -> Iterator[Any]:
    client: MongoClient[dict[str, Any]] = MongoClient(mongo_uri, serverSelectionTimeoutMS=10_000)
    try:
        yield client[database_name]["codec"]
    finally:
        client.drop_database(database_name)
        client.close()


def test_the_database_stores_the_sub_documents(collection: Any, tracked: Anchor) -> None:
    anchors = [
        tracked.replace(symbol="coffee_mug-4", matching=MATCHING, tracking=TRACKED),
        tracked.replace(symbol="coffee_mug-5", matching=MATCHING, tracking=LOST),
        tracked.replace(symbol="coffee_mug-6"),
    ]
    collection.insert_many([encode_anchor(a, rev=1, updated=a.last_seen) for a in anchors])
    loaded = {a.symbol: a for a in map(decode_anchor, collection.find())}
    for anchor in anchors:
        assert loaded[anchor.symbol].matching == anchor.matching
        assert loaded[anchor.symbol].tracking == anchor.tracking

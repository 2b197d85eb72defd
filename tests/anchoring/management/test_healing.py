"""Healing: an object whose first view on its return was not recognised gets its old anchor
back on the next frames, on the real store (FerretDB) with the shipped match model."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from anchoring.management import Action, AnchorManager, ManagerConfig, MatchConfig
from anchoring.perception.percept import PerceptAttributes
from anchoring.store import AnchorChange, AnchorStore

pytestmark = pytest.mark.anyio

P = Callable[..., PerceptAttributes]
T0 = 1_700_000_000.0
HERE, THERE = (0.0, 0.0, 0.8), (0.6, 0.0, 0.8)


async def _leave_and_return(manager: AnchorManager, percept: P, **back: object) -> str:
    """A red mug seen for a second, gone for 4 s, then half in view 0.6 m away (a sliver at
    the image edge that neither the model nor the appearance rule takes): acquired anew.
    Returns the old anchor's symbol."""
    for dt in (0.0, 0.5, 1.0):
        report = await manager.process([percept(position=HERE)], T0 + dt)
    old = report.outcomes[0].symbol
    sliver = percept(
        position=THERE, extent=(0.02, 0.02, 0.03), top=(("cup", 0.5), ("coffee_mug", 0.2))
    )
    first = await manager.process([sliver], T0 + 5.0)
    assert first.outcomes[0].action is Action.ACQUIRED
    return old


async def test_the_next_full_view_heals_the_new_anchor_into_the_old(
    store: AnchorStore, percept: P
) -> None:
    heard: list[AnchorChange] = []
    store.add_listener(heard.extend)
    manager = AnchorManager(store)
    old = await _leave_and_return(manager, percept)
    young = store.index.get("cup-1")
    assert young is not None

    report = await manager.process([percept(position=THERE)], T0 + 5.5)

    (outcome,) = report.outcomes
    assert (outcome.symbol, outcome.action, outcome.absorbed) == (old, Action.REACQUIRED, "cup-1")
    assert manager.matcher.last_stats.healed == 1
    keeper = store.index.get(old)
    assert keeper is not None
    assert keeper.position == pytest.approx(THERE)  # where it is now, not where it was
    assert "cup-1" in keeper.merged
    assert store.index.get("cup-1") is keeper  # the young symbol stays valid, as an alias
    assert [a.symbol for a in store.index] == [old]
    assert {(c.symbol, c.merged_into) for c in heard if c.anchor is None} == {("cup-1", old)}
    # and the next frame simply re-acquires the old anchor
    after = await manager.process([percept(position=THERE)], T0 + 6.0)
    assert (after.outcomes[0].symbol, after.outcomes[0].absorbed) == (old, None)


async def test_another_colour_in_its_place_is_not_healed(store: AnchorStore, percept: P) -> None:
    manager = AnchorManager(store)
    await _leave_and_return(manager, percept)
    report = await manager.process([percept("cup", THERE, color="blue")], T0 + 5.5)
    assert report.outcomes[0].absorbed is None
    assert len(list(store.index)) == 2


async def test_healing_can_be_turned_off(store: AnchorStore, percept: P) -> None:
    config = ManagerConfig(match=MatchConfig(heal_window_s=0.0))
    manager = AnchorManager(store, config=config)
    await _leave_and_return(manager, percept)
    report = await manager.process([percept(position=THERE)], T0 + 5.5)
    assert (report.outcomes[0].symbol, report.outcomes[0].absorbed) == ("cup-1", None)


async def test_a_heal_after_the_older_anchor_was_deleted_leaves_the_frame_standing(
    store: AnchorStore, percept: P
) -> None:
    manager = AnchorManager(store)
    old = await _leave_and_return(manager, percept)
    # another writer deletes the older anchor while the frame is being matched
    real_apply = store.apply

    async def apply_then_delete(batch, **kw):  # type: ignore[no-untyped-def]
        changes = await real_apply(batch, **kw)
        await store.delete(old)
        return changes

    store.apply = apply_then_delete  # type: ignore[method-assign]
    try:
        report = await manager.process([percept(position=THERE)], T0 + 5.5)
    finally:
        del store.apply
    assert (report.outcomes[0].symbol, report.outcomes[0].absorbed) == (old, None)
    assert store.index.get("cup-1") is not None  # nothing merged, nothing lost

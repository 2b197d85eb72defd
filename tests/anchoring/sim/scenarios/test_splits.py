"""The evaluation protocol: seeds and families split into train, tune and test."""

from __future__ import annotations

import itertools

import pytest

from anchoring.sim.scenarios import BUILDERS
from anchoring.sim.scenarios.splits import (
    SEED_RANGES,
    TEST_ONLY,
    Split,
    SplitError,
    check_family,
    families,
    first_seed,
    seeds,
    split_of,
)


@pytest.mark.parametrize(
    ("seed", "split"),
    [(0, Split.TRAIN), (4_999, Split.TRAIN), (5_000, Split.TUNE), (9_999, Split.TUNE),
     (10_000, Split.TEST), (123_456, Split.TEST)],
)  # fmt: skip
def test_every_seed_has_one_split(seed: int, split: Split) -> None:
    assert split_of(seed) is split


def test_the_ranges_do_not_overlap_and_test_starts_at_ten_thousand() -> None:
    spans = sorted((r.start, r.stop) for r in SEED_RANGES.values())
    assert all(a[1] <= b[0] for a, b in itertools.pairwise(spans))
    assert first_seed(Split.TEST) == 10_000


def test_seeds_default_to_the_start_of_the_split() -> None:
    assert list(seeds(Split.TUNE, 3)) == [5_000, 5_001, 5_002]
    assert list(seeds(Split.TEST, 2, 10_500)) == [10_500, 10_501]


@pytest.mark.parametrize(
    ("split", "runs", "start"),
    [(Split.TUNE, 10, 9_995), (Split.TEST, 1, 100), (Split.TRAIN, 0, None),
     (Split.TRAIN, 1, -1)],
)  # fmt: skip
def test_seeds_outside_the_split_are_refused(split: Split, runs: int, start: int | None) -> None:
    with pytest.raises(SplitError, match=str(split)):
        seeds(split, runs, start)


def test_negative_seeds_belong_to_no_split() -> None:
    with pytest.raises(SplitError, match="no split"):
        split_of(-3)


def test_at_least_two_whole_families_appear_only_in_test() -> None:
    assert len(TEST_ONLY) >= 2
    assert set(BUILDERS) >= TEST_ONLY
    for split in (Split.TRAIN, Split.TUNE):
        held = families(split, BUILDERS)
        assert TEST_ONLY.isdisjoint(held)
        for name in TEST_ONLY:
            with pytest.raises(SplitError, match="only in the test split"):
                check_family(split, name)
    assert set(families(Split.TEST, BUILDERS)) == set(BUILDERS)

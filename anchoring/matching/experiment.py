"""The evaluation protocol shared by the training script and ``anchor-eval``.

* **Training runs**: the families of the train split (:func:`training_families`) with the
  seeds :data:`TRAIN_SEEDS`, rendered and perceived, pairs from every :data:`PAIR_STRIDE`-th
  frame. The Fig 4.9 table splits these runs 70/30 *by run* (pairs of one run never sit on
  both sides: consecutive frames are near-duplicates).
* **Held-out runs**: the families of the tune or test split with their seeds
  (:mod:`anchoring.sim.scenarios.splits`), never used for training; the sequence metrics
  anchor them end to end with :class:`AnchorManager`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Final

import numpy as np

from anchoring.matching.dataset import PairSet, scenario_pairs
from anchoring.sim.scenarios import AMBIGUOUS, BUILDERS, ConfusionModel, Scenario, build
from anchoring.sim.scenarios.splits import Split, families, seeds

TRAIN_SEEDS: Final = tuple(range(8))  # the train split's first seeds
HELD_OUT_RUNS: Final = 4  # seeds per family of the tune or test split
PAIR_STRIDE: Final = 2
TEST_FRACTION: Final = 0.3


def default_cache_dir() -> Path:
    from anchoring.store.embedded import var_dir

    return var_dir() / "cache" / "scenarios"


def training_families() -> tuple[str, ...]:
    """The families pairs are drawn from: the train split's, less the ambiguous ones, whose
    labels contradict what the features can show (a look-alike at the same spot labelled a
    new object would teach the model that a returning object is a stranger)."""
    return tuple(n for n in families(Split.TRAIN, BUILDERS) if n not in AMBIGUOUS)


def held_out_seeds(split: Split = Split.TEST, runs: int = HELD_OUT_RUNS) -> tuple[int, ...]:
    return tuple(seeds(split, runs))


def training_scenarios(
    seeds: Sequence[int] = TRAIN_SEEDS, names: Sequence[str] | None = None
) -> list[Scenario]:
    return [build(name, seed) for seed in seeds for name in (names or training_families())]


def held_out_scenarios(
    seeds: Sequence[int], names: Sequence[str] | None = None, split: Split = Split.TEST
) -> list[Scenario]:
    return [build(name, seed) for seed in seeds for name in (names or families(split, BUILDERS))]


def training_pairs(
    scenarios: Sequence[Scenario],
    *,
    confusion: ConfusionModel | None = None,
    cache_dir: Path | None = None,
    progress: Callable[[int], object] | None = None,
) -> PairSet:
    """Labelled pairs of the training runs (noise seeded by each scenario's seed)."""
    parts = [
        scenario_pairs(
            [sc],
            seed=sc.seed,
            confusion=confusion,
            cache_dir=cache_dir,
            stride=PAIR_STRIDE,
            progress=progress,
        )
        for sc in scenarios
    ]
    return PairSet.concat(parts)


def split_by_run(
    pairs: PairSet, test_fraction: float = TEST_FRACTION, seed: int = 0
) -> tuple[PairSet, PairSet]:
    """A train/test split of whole scenario runs, stratified by scenario name."""
    rng = np.random.default_rng(seed)
    by_name: dict[str, list[int]] = {}
    for g, key in enumerate(pairs.groups):
        by_name.setdefault(key.rsplit("-", 1)[0], []).append(g)
    test: set[int] = set()
    for members in by_name.values():
        shuffled = list(rng.permutation(members))
        test.update(int(g) for g in shuffled[: max(1, round(test_fraction * len(shuffled)))])
    is_test = np.isin(pairs.group, sorted(test))
    return pairs.subset(~is_test), pairs.subset(is_test)

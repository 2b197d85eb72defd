"""Ground-truth scenario sequences for anchoring (identities, hard cases, CNN-like noise)."""

from anchoring.sim.scenarios.confusion import ConfusionModel, synset_of
from anchoring.sim.scenarios.families import AMBIGUOUS, BUILDERS, build
from anchoring.sim.scenarios.library import Scenario
from anchoring.sim.scenarios.runner import ScenarioFrame, run_scenario, to_world

__all__ = [
    "AMBIGUOUS",
    "BUILDERS",
    "ConfusionModel",
    "Scenario",
    "ScenarioFrame",
    "build",
    "run_scenario",
    "synset_of",
    "to_world",
]

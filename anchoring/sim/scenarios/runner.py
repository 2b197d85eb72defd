"""Run a scenario through rendering and the real perception pipeline, with ground truth.

Each frame is rendered (noisy depth, holes, shading), segmented and measured by
:class:`~anchoring.perception.pipeline.Pipeline`; every percept gets the ground-truth object
id under its mask (0 for a spurious segment) and CNN-like class hypotheses from a
:class:`~anchoring.sim.scenarios.confusion.ConfusionModel` (the real CNN cannot name
primitive shapes). Positions are moved from the camera frame to the world (map) frame, as a
robot would with its transform tree, so anchors live in one frame whatever the camera does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from anchoring.perception.percept import Classification, PerceptAttributes
from anchoring.perception.pipeline import Pipeline
from anchoring.sim.scenarios.confusion import ConfusionModel, synset_of
from anchoring.sim.scenarios.library import Scenario
from anchoring.sim.scenes import BACKGROUND_ID, Camera, ObjectTruth, label_percepts, pipeline_config


@dataclass(frozen=True, slots=True, eq=False)
class ScenarioFrame:
    """One perceived frame with ground truth.

    Attributes:
        index: frame number in the sequence.
        t: acquisition time, seconds since the epoch.
        percepts: measured percepts (world frame), with class hypotheses.
        labels: per percept, the ground-truth object id (0 = not an object).
        truth: every object in the scene at ``t``, visible or not.
    """

    index: int
    t: float
    percepts: tuple[PerceptAttributes, ...]
    labels: tuple[int, ...]
    truth: tuple[ObjectTruth, ...] = field(default=(), repr=False)

    @property
    def visible(self) -> frozenset[int]:
        """Ids of the objects the sensor sees at least partly."""
        return frozenset(t.object_id for t in self.truth if t.visible)


def to_world(camera: Camera, p: tuple[float, float, float]) -> tuple[float, float, float]:
    """A camera-frame point (x right, y down, z forward) in world coordinates."""
    w = np.asarray(camera.position) + camera.rotation() @ np.asarray(p, dtype=np.float64)
    return (float(w[0]), float(w[1]), float(w[2]))


def scenario_pipeline(scenario: Scenario) -> Pipeline:
    """The perception pipeline configured for the scenario's camera.

    The scenarios render at 320x240; the pipeline then works at full resolution (step 1),
    which gives the same grid as 640x480 frames decimated by 2, and keeps clusters of 80
    points or more.
    """
    camera = scenario.sequence.camera
    step = 1 if camera.intrinsics.width <= 320 else 2
    config = pipeline_config(camera, step=step)
    # far, small objects (a tennis ball at the back of the table) cover ~120 pixels at
    # 320x240: keep clusters from 80 points on
    clusters = dataclasses.replace(config.clusters, min_points=min(config.clusters.min_points, 80))
    return Pipeline(dataclasses.replace(config, clusters=clusters))


def run_scenario(
    scenario: Scenario,
    *,
    confusion: ConfusionModel | None = None,
    seed: int = 0,
    pipeline: Pipeline | None = None,
    stride: int = 1,
) -> Iterator[ScenarioFrame]:
    """Render and perceive every ``stride``-th frame of ``scenario``.

    Class hypotheses follow ``confusion`` (default: the scenario's own, else
    :class:`ConfusionModel`, top-1 73%, top-5 92%); a spurious segment gets a
    low-confidence random class.
    """
    if confusion is None:
        confusion = scenario.confusion if scenario.confusion is not None else ConfusionModel()
    pipeline = pipeline if pipeline is not None else scenario_pipeline(scenario)
    rng = np.random.default_rng([seed, 17])
    categories = scenario.categories()
    previous: dict[int, tuple[Classification, ...]] = {}
    for sim in scenario.sequence.frames(seed=seed):
        if sim.index % stride:
            continue
        camera = sim.scene.camera  # may move (a panning sequence)
        percepts = pipeline.process(sim.frame)
        labels = label_percepts(percepts, sim.rendered)
        out: list[PerceptAttributes] = []
        for p, label in zip(percepts, labels, strict=True):
            a = p.attributes
            if label != BACKGROUND_ID:
                top = confusion.classify(categories[label], rng, previous.get(label))
                previous[label] = top
            else:
                cat = confusion.vocabulary[int(rng.integers(len(confusion.vocabulary)))]
                top = (Classification(cat, synset_of(cat), float(rng.uniform(0.05, 0.3))),)
            best = top[0]
            out.append(
                PerceptAttributes(
                    to_world(camera, a.position),
                    a.extent,
                    a.color_histogram,
                    a.fsum,
                    best.category,
                    best.synset,
                    best.probability,
                    top,
                    a.color,
                    a.size,
                    "table",
                )
            )
        yield ScenarioFrame(
            sim.index, sim.frame.stamp, tuple(out), tuple(labels), sim.rendered.truth
        )

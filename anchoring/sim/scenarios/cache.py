"""A disk cache of perceived scenario frames (rendering + perception is ~60 ms a frame).

Frames are stored per scenario run as one ``.npz`` (numeric arrays plus a JSON part for the
class hypotheses and the ground truth), keyed by everything the result depends on: the
scenario name and seed, the noise seed, the confusion model, the camera resolution and
:data:`CACHE_VERSION`. No pickled objects are read back.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import uuid
import zipfile
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, Final

import numpy as np

from anchoring.model import COLOR_HIST_BINS, FSUM_SHAPE, ColorName, SizeName
from anchoring.perception.percept import Classification, PerceptAttributes
from anchoring.sim.scenarios.confusion import ConfusionModel
from anchoring.sim.scenarios.library import Scenario
from anchoring.sim.scenarios.runner import ScenarioFrame, run_scenario
from anchoring.sim.scenes import ObjectTruth

CACHE_VERSION: Final = 1


def cache_key(scenario: Scenario, seed: int, confusion: ConfusionModel) -> str:
    intr = scenario.sequence.camera.intrinsics
    spec = {
        "v": CACHE_VERSION,
        "scenario": scenario.key,
        "seed": seed,
        "confusion": dataclasses.asdict(confusion),
        "resolution": [intr.width, intr.height],
        "fps": scenario.sequence.fps,
        "duration": scenario.sequence.duration,
    }
    digest = hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:12]
    return f"{scenario.key}-s{seed}-{digest}"


def save_frames(path: Path, frames: Iterable[ScenarioFrame]) -> None:
    """Write frames to ``path`` (``.npz``)."""
    frames = list(frames)
    percepts = [
        (f.index, p, label) for f in frames for p, label in zip(f.percepts, f.labels, strict=True)
    ]
    meta = {
        "frames": [[f.index, f.t] for f in frames],
        "truth": [
            [
                [t.object_id, t.category, list(t.position), t.yaw, list(t.extent), t.pixels]
                for t in f.truth
            ]
            for f in frames
        ],
        "percepts": [
            {
                "frame": i,
                "label": label,
                "top_k": [[c.category, c.synset, c.probability] for c in p.top_k],
                "color": p.color.value if p.color else None,
                "size": p.size.value if p.size else None,
                "location": p.location,
            }
            for i, p, label in percepts
        ],
    }
    arrays: dict[str, Any] = {
        "position": np.array([p.position for _, p, _ in percepts], dtype=np.float64).reshape(-1, 3),
        "extent": np.array([p.extent for _, p, _ in percepts], dtype=np.float64).reshape(-1, 3),
        "hist": np.array([p.color_histogram for _, p, _ in percepts], dtype=np.float32).reshape(
            -1, *COLOR_HIST_BINS
        ),
        "fsum": np.array([p.fsum for _, p, _ in percepts], dtype=np.float32).reshape(
            -1, *FSUM_SHAPE
        ),
        "meta": np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8),
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    # Each writer its own temporary file: two processes perceiving the same run at once (a
    # --jobs pool and another command) both write it, and the last rename wins intact.
    tmp = path.with_suffix(f".{os.getpid()}-{uuid.uuid4().hex[:8]}.tmp.npz")
    try:
        with tmp.open("wb") as fh:
            np.savez_compressed(fh, **arrays)
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


def load_frames(path: Path) -> list[ScenarioFrame]:
    """Read frames written by :func:`save_frames`.

    Raises:
        OSError, ValueError: the file is missing or damaged.
    """
    try:
        with np.load(path, allow_pickle=False) as z:
            meta: dict[str, Any] = json.loads(bytes(z["meta"]).decode())
            pos, ext, hist, fsum = z["position"], z["extent"], z["hist"], z["fsum"]
    except (KeyError, zipfile.BadZipFile, EOFError) as exc:
        raise ValueError(f"damaged scenario cache {path}: {exc}") from exc
    by_frame: dict[int, list[tuple[PerceptAttributes, int]]] = {}
    for k, info in enumerate(meta["percepts"]):
        top = tuple(Classification(str(c), str(s), float(p)) for c, s, p in info["top_k"])
        best = top[0] if top else Classification("", "", 0.0)
        p = PerceptAttributes(
            (float(pos[k, 0]), float(pos[k, 1]), float(pos[k, 2])),
            (float(ext[k, 0]), float(ext[k, 1]), float(ext[k, 2])),
            hist[k].copy(),
            fsum[k].copy(),
            best.category,
            best.synset,
            best.probability,
            top,
            ColorName(info["color"]) if info["color"] else None,
            SizeName(info["size"]) if info["size"] else None,
            str(info["location"]),
        )
        by_frame.setdefault(int(info["frame"]), []).append((p, int(info["label"])))
    out = []
    for (index, t), truth in zip(meta["frames"], meta["truth"], strict=True):
        items = by_frame.get(int(index), [])
        out.append(
            ScenarioFrame(
                int(index),
                float(t),
                tuple(p for p, _ in items),
                tuple(label for _, label in items),
                tuple(
                    ObjectTruth(int(o), str(c), _v3(p), (0.0, 0.0, 0.0), float(y), _v3(e), int(n))
                    for o, c, p, y, e, n in truth
                ),
            )
        )
    return out


def _v3(v: list[float]) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def cached_frames(
    scenario: Scenario,
    *,
    seed: int = 0,
    confusion: ConfusionModel | None = None,
    cache_dir: Path | None = None,
    progress: Callable[[int], object] | None = None,
) -> list[ScenarioFrame]:
    """The perceived frames of a scenario run, from ``cache_dir`` when present.

    Without ``cache_dir`` the scenario is rendered and perceived every time.
    ``progress`` is called with 1 per frame produced (rendered or loaded).
    """
    if confusion is None:
        confusion = scenario.confusion if scenario.confusion is not None else ConfusionModel()
    path = None
    if cache_dir is not None:
        path = cache_dir / f"{cache_key(scenario, seed, confusion)}.npz"
        if path.is_file():
            try:
                frames = load_frames(path)
            except (OSError, ValueError):
                frames = []  # damaged: render again
            if frames:
                if progress is not None:
                    progress(len(frames))
                return frames
    frames = []
    for frame in run_scenario(scenario, confusion=confusion, seed=seed):
        frames.append(frame)
        if progress is not None:
            progress(1)
    if path is not None:
        save_frames(path, frames)
    return frames

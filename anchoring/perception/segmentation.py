"""Euclidean connected components on the image grid (§4.2.2).

Two 4-neighbours are connected when their 3-D distance is below a depth-dependent
threshold. Pixels whose every candidate neighbour is connected ("interior") are labelled
with OpenCV's two-pass connected components — two adjacent interior pixels are always
connected in 3-D, so this is exact on them — and the remaining pixels next to a depth jump
join the label of a neighbour they are connected to. Everything is a handful of vectorised
passes over the grid, with no per-point loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

FloatImage = NDArray[np.float32]
Mask = NDArray[np.bool_]
Labels = NDArray[np.int32]


@dataclass(frozen=True, slots=True)
class ClusterParams:
    """Connected-component tolerances: neighbours closer than ``distance + relative * z``.

    ``min_points`` is in pixels of the grid clustered (the pipeline counts full-resolution
    pixels and scales it to its decimated grid).
    """

    distance: float = 0.01
    relative: float = 0.02
    min_points: int = 240
    max_points: int | None = None


@dataclass(frozen=True, slots=True)
class Component:
    """One connected component: its label in the label image, pixel bbox and pixel count."""

    label: int
    x: int
    y: int
    w: int
    h: int
    area: int


_ONES3 = np.ones((1, 3), dtype=np.float32)


def squared_norm(v: FloatImage) -> FloatImage:
    """Per-pixel squared length ``(H, W)`` float32 of a 3-channel image ``(H, W, 3)``.

    OpenCV's multiply and channel sum: about 4x faster than ``einsum`` on a whole grid.
    """
    out: FloatImage = np.asarray(cv2.transform(cv2.multiply(v, v), _ONES3), dtype=np.float32)
    return out.reshape(v.shape[:2])


def difference(a: FloatImage, b: FloatImage) -> FloatImage:
    """``a - b`` of two ``(H, W, 3)`` float32 images (views allowed), in one OpenCV pass."""
    out: FloatImage = np.asarray(cv2.subtract(a, b), dtype=np.float32)
    return out


def _edges(xyz: FloatImage, cand: Mask, params: ClusterParams) -> tuple[Mask, Mask]:
    """Connectivity of right and down neighbours: ``(H, W-1)`` and ``(H-1, W)`` bool."""
    z = xyz[..., 2]
    tr = params.distance + params.relative * np.fmin(z[:, 1:], z[:, :-1])
    td = params.distance + params.relative * np.fmin(z[1:, :], z[:-1, :])
    with np.errstate(invalid="ignore"):
        ok_r = squared_norm(difference(xyz[:, 1:], xyz[:, :-1])) < tr * tr
        ok_d = squared_norm(difference(xyz[1:, :], xyz[:-1, :])) < td * td
    ok_r &= cand[:, 1:] & cand[:, :-1]
    ok_d &= cand[1:, :] & cand[:-1, :]
    return ok_r, ok_d


def connected_components(
    xyz: FloatImage, candidates: Mask, params: ClusterParams = ClusterParams()
) -> tuple[Labels, list[Component]]:
    """Label Euclidean clusters of the candidate pixels.

    Args:
        xyz: ``(H, W, 3)`` float32 organized cloud.
        candidates: ``(H, W)`` bool pixels to cluster (valid, off the planes).

    Returns:
        ``(H, W)`` int32 labels (0 = none) and the components with at least
        ``params.min_points`` pixels, largest first.
    """
    cand = candidates & np.isfinite(xyz[..., 2])
    ok_r, ok_d = _edges(xyz, cand, params)
    # a pixel is cut if some candidate neighbour is not connected to it
    cut = np.zeros_like(cand)
    right_cand = cand[:, :-1] & cand[:, 1:]
    down_cand = cand[:-1, :] & cand[1:, :]
    broken_r = right_cand & ~ok_r
    broken_d = down_cand & ~ok_d
    cut[:, :-1] |= broken_r
    cut[:, 1:] |= broken_r
    cut[:-1, :] |= broken_d
    cut[1:, :] |= broken_d
    interior = (cand & ~cut).astype(np.uint8)
    n, labels = cv2.connectedComponents(interior, connectivity=4, ltype=cv2.CV_32S)
    # cut pixels join a connected neighbour's label (two sweeps reach 2-pixel-wide seams)
    for _ in range(2):
        pending = cand & (labels == 0)
        if not pending.any():
            break
        new = labels.copy()
        new[:, :-1] = np.where(
            pending[:, :-1] & ok_r & (new[:, :-1] == 0), labels[:, 1:], new[:, :-1]
        )
        new[:, 1:] = np.where(pending[:, 1:] & ok_r & (new[:, 1:] == 0), labels[:, :-1], new[:, 1:])
        new[:-1, :] = np.where(
            pending[:-1, :] & ok_d & (new[:-1, :] == 0), labels[1:, :], new[:-1, :]
        )
        new[1:, :] = np.where(pending[1:, :] & ok_d & (new[1:, :] == 0), labels[:-1, :], new[1:, :])
        labels = new
    areas = np.bincount(labels.ravel(), minlength=n)
    keep = np.flatnonzero(areas >= params.min_points)
    keep = keep[keep != 0]
    if params.max_points is not None:
        keep = keep[areas[keep] <= params.max_points]
    remap = np.zeros(n, dtype=np.int32)
    order = keep[np.argsort(-areas[keep], kind="stable")]
    remap[order] = np.arange(1, order.size + 1, dtype=np.int32)
    labels = remap[np.asarray(labels, dtype=np.intp)]
    comps = _bboxes(labels, areas[order]) if order.size else []
    return labels, comps


def _bboxes(labels: Labels, areas: NDArray[np.int64]) -> list[Component]:
    """Pixel bounding boxes of labels ``1..len(areas)``, whose pixel counts are ``areas``
    (one C pass)."""
    from scipy import ndimage

    out = []
    boxes = ndimage.find_objects(labels, max_label=len(areas))
    for k, ((ys, xs), area) in enumerate(zip(boxes, areas.tolist(), strict=True), start=1):
        out.append(Component(k, xs.start, ys.start, xs.stop - xs.start, ys.stop - ys.start, area))
    return out

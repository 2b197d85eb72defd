"""Gradient-boosted trees as arrays: export a scikit-learn ``HistGradientBoostingClassifier``
(optionally calibrated) and evaluate it with numpy, every tree at once.

The trees of a fitted model are packed into flat node arrays, one row of nodes per tree
(:func:`pack`); a leaf points at itself, so that walking ``depth`` steps from every root
lands every sample on its leaf in every tree without a branch per node
(:func:`raw_scores`). The raw score is the model's log-odds (leaf values already carry the
learning rate); a sigmoid calibration (Platt: ``P = 1 / (1 + exp(a f + b))``, as
``CalibratedClassifierCV(method="sigmoid")`` fits it) maps it to a probability.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from anchoring.matching.errors import MatchModelError, NotFittedError

Array = NDArray[np.float64]


def pack(estimator: Any) -> tuple[dict[str, NDArray[Any]], dict[str, Any]]:
    """The node arrays and params of a fitted binary ``HistGradientBoostingClassifier``, or
    of a ``CalibratedClassifierCV`` (sigmoid, ``ensemble=False``) around one.

    Returns:
        arrays ``tree_*`` of shape ``(trees, nodes)`` (``tree_value`` float64, the others
        int32 / float64), ``baseline`` ``(1,)`` and, when calibrated, ``calibration``
        ``(2,)`` = ``(a, b)``; params ``{"depth": int}``.

    Raises:
        NotFittedError: the estimator is not fitted.
        MatchModelError: it is not of a kind that can be packed (multi-class, categorical
            features, isotonic or ensemble calibration).
    """
    from sklearn.calibration import CalibratedClassifierCV
    from sklearn.ensemble import HistGradientBoostingClassifier

    calibration: Array | None = None
    est = estimator
    if isinstance(est, CalibratedClassifierCV):
        if not hasattr(est, "calibrated_classifiers_"):
            raise NotFittedError("the estimator is not fitted")
        if len(est.calibrated_classifiers_) != 1 or est.method != "sigmoid":
            raise MatchModelError("only one sigmoid-calibrated model (ensemble=False) packs")
        inner = est.calibrated_classifiers_[0]
        calibrator = inner.calibrators[0]
        calibration = np.array([calibrator.a_, calibrator.b_], dtype=np.float64)
        est = inner.estimator
    if not isinstance(est, HistGradientBoostingClassifier):
        raise MatchModelError(f"cannot pack a {type(est).__name__} as trees")
    if not hasattr(est, "_predictors"):
        raise NotFittedError("the estimator is not fitted")
    if any(len(per_iter) != 1 for per_iter in est._predictors):
        raise MatchModelError("only binary boosted trees pack (one tree per iteration)")
    trees = [per_iter[0].nodes for per_iter in est._predictors]
    if any(bool(t["is_categorical"].any()) for t in trees):
        raise MatchModelError("trees with categorical splits do not pack")
    width = max(len(t) for t in trees)
    shape = (len(trees), width)
    feature = np.zeros(shape, np.int32)
    threshold = np.full(shape, np.inf)
    left = np.tile(np.arange(width, dtype=np.int32), (len(trees), 1))  # a leaf loops
    right = left.copy()
    value = np.zeros(shape)
    depth = 0
    for i, nodes in enumerate(trees):
        n = len(nodes)
        split = nodes["is_leaf"] == 0
        feature[i, :n] = np.where(split, nodes["feature_idx"], 0)
        threshold[i, :n] = np.where(split, nodes["num_threshold"], np.inf)
        left[i, :n] = np.where(split, nodes["left"], np.arange(n))
        right[i, :n] = np.where(split, nodes["right"], np.arange(n))
        value[i, :n] = np.where(split, 0.0, nodes["value"])
        depth = max(depth, int(nodes["depth"].max()))
    arrays: dict[str, NDArray[Any]] = {
        "tree_feature": feature,
        "tree_threshold": threshold,
        "tree_left": left,
        "tree_right": right,
        "tree_value": value,
        "baseline": np.asarray(est._baseline_prediction, dtype=np.float64).ravel()[:1],
    }
    if calibration is not None:
        arrays["calibration"] = calibration
    return arrays, {"depth": depth}


def raw_scores(arrays: dict[str, NDArray[Any]], depth: int, X: Array) -> Array:
    """The boosted log-odds of ``(n, d)`` samples; ``(n,)``.

    Every sample walks every tree at once: ``depth`` steps of a gather over the flat node
    arrays (a sample at a leaf stays there).
    """
    feature = arrays["tree_feature"]
    n_trees, width = feature.shape
    offsets = (np.arange(n_trees, dtype=np.intp) * width)[None, :]
    feat = feature.ravel()
    thr = arrays["tree_threshold"].ravel()
    left = arrays["tree_left"].ravel()
    right = arrays["tree_right"].ravel()
    flat_x = np.ascontiguousarray(X, dtype=np.float64).ravel()
    rows = (np.arange(len(X), dtype=np.intp) * X.shape[1])[:, None]
    node = np.zeros((len(X), n_trees), dtype=np.intp)
    for _ in range(depth):
        at = node + offsets
        go_left = flat_x[rows + feat[at]] <= thr[at]
        node = np.where(go_left, left[at], right[at])
    values = arrays["tree_value"].ravel()[node + offsets]
    return np.asarray(values.sum(axis=1) + float(arrays["baseline"][0]), dtype=np.float64)


def probabilities(arrays: dict[str, NDArray[Any]], depth: int, X: Array) -> Array:
    """``P(match)``: the calibrated sigmoid of the raw score, or its plain logistic."""
    raw = raw_scores(arrays, depth, X)
    calibration = arrays.get("calibration")
    if calibration is not None:
        a, b = float(calibration[0]), float(calibration[1])
        return np.asarray(1.0 / (1.0 + np.exp(np.clip(a * raw + b, -700, 700))), np.float64)
    return np.asarray(0.5 * (1.0 + np.tanh(0.5 * raw)), dtype=np.float64)

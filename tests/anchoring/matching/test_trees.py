"""Boosted trees packed as arrays: the same probabilities as scikit-learn, refusals named."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from sklearn.calibration import CalibratedClassifierCV
from sklearn.ensemble import HistGradientBoostingClassifier

from anchoring.matching.classifiers import ClassifierName, make_classifier
from anchoring.matching.errors import MatchModelError, NotFittedError
from anchoring.matching.model import Kind, export_model, load_model


@pytest.fixture(scope="module")
def data() -> tuple[Any, Any, Any]:
    rng = np.random.default_rng(4)
    X = rng.random((3000, 6))
    y = (X[:, 0] * X[:, 2] + 0.4 * X[:, 1] + 0.1 * rng.standard_normal(3000)) > 0.55
    return X, y.astype(np.int64), rng.random((400, 6))


@pytest.mark.parametrize(
    "make",
    [
        pytest.param(lambda: make_classifier(ClassifierName.HGB), id="calibrated (shipped kind)"),
        pytest.param(lambda: HistGradientBoostingClassifier(max_iter=30), id="plain"),
        pytest.param(
            lambda: HistGradientBoostingClassifier(max_iter=20, max_depth=2), id="shallow"
        ),
    ],
)
def test_packed_trees_give_scikit_learns_probabilities(
    make: Any, data: tuple[Any, Any, Any], tmp_path: Path
) -> None:
    X, y, X_new = data
    estimator = make().fit(X, y)
    model = load_model(export_model(estimator, {"classifier": "hgb"}).save(tmp_path / "t.npz"))
    assert model.kind == Kind.TREES
    np.testing.assert_allclose(
        model.predict_proba(X_new), estimator.predict_proba(X_new)[:, 1], atol=1e-12
    )
    np.testing.assert_array_equal(model.predict(X_new), estimator.predict(X_new) == 1)


@pytest.mark.parametrize(
    ("make", "error", "message"),
    [
        (HistGradientBoostingClassifier, NotFittedError, "not fitted"),
        (
            lambda: CalibratedClassifierCV(HistGradientBoostingClassifier(max_iter=5), cv=2)
            .fit(np.random.default_rng(0).random((60, 6)), np.arange(60) % 2),
            MatchModelError,
            "ensemble=False",
        ),
        (
            lambda: HistGradientBoostingClassifier(max_iter=5)
            .fit(np.random.default_rng(0).random((90, 6)), np.arange(90) % 3),
            MatchModelError,
            "0 and 1",
        ),
    ],
)  # fmt: skip
def test_trees_that_cannot_be_packed_are_refused(make: Any, error: type, message: str) -> None:
    with pytest.raises(error, match=message):
        export_model(make())

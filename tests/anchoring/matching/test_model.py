"""Learned match classifiers: export to portable models, persistence, clear load errors."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from anchoring.matching.classifiers import (
    UNLABELLED,
    ClassifierName,
    histogram_intersection,
    make_classifier,
)
from anchoring.matching.errors import MatchModelError, NotFittedError
from anchoring.matching.features import FEATURES
from anchoring.matching.model import (
    FORMAT,
    FORMAT_VERSION,
    MatchModel,
    export_model,
    load_default_model,
    load_model,
    mean_of,
)


@pytest.fixture(scope="module")
def data() -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
    """Similarity-like vectors: matches have high position and colour similarity."""
    rng = np.random.default_rng(0)
    X = rng.random((300, len(FEATURES)))
    y = ((X[:, 1] + X[:, 2] + 0.15 * rng.standard_normal(300)) > 1.1).astype(np.int64)
    return X, y, rng.random((200, len(FEATURES)))


@pytest.mark.parametrize("name", list(ClassifierName))
def test_exported_model_predicts_like_the_estimator(
    name: ClassifierName, data: tuple[Any, Any, Any], tmp_path: Path
) -> None:
    X, y, X_new = data
    labels = y.copy()
    if name.semi_supervised:
        labels[60:] = UNLABELLED
    estimator = make_classifier(name).fit(X, labels)
    path = export_model(estimator, {"classifier": name.value}).save(tmp_path / "m.npz")
    model = load_model(path)
    assert model.name == name.value
    np.testing.assert_array_equal(model.predict(X_new), estimator.predict(X_new) == 1)
    assert model.decision_function(X_new).shape == (len(X_new),)


def test_histogram_intersection_kernel() -> None:
    X = np.array([[0.2, 0.5], [1.0, 0.0]])
    Y = np.array([[0.3, 0.4]])
    np.testing.assert_allclose(histogram_intersection(X, Y), [[0.2 + 0.4], [0.3 + 0.0]])


def test_hik_svm_fast_path_equals_the_kernel_expansion(data: tuple[Any, Any, Any]) -> None:
    X, y, X_new = data
    estimator = make_classifier(ClassifierName.NU_SVM_HIK).fit(X, y)
    model = export_model(estimator)
    sv, alpha = model.arrays["support_vectors"], model.arrays["dual_coef"]
    direct = histogram_intersection(X_new, sv) @ alpha + model.arrays["intercept"][0]
    np.testing.assert_allclose(model.decision_function(X_new), direct, atol=1e-9)
    np.testing.assert_allclose(
        model.decision_function(X_new), estimator.decision_function(X_new), atol=1e-6
    )


def test_unfitted_estimator_is_refused() -> None:
    with pytest.raises(NotFittedError):
        export_model(make_classifier(ClassifierName.MLP))


def _write_npz(path: Path, header: dict[str, Any] | None, **arrays: Any) -> Path:
    payload = dict(arrays)
    if header is not None:
        payload["__header__"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    with path.open("wb") as fh:
        np.savez(fh, **payload)
    return path


def _header(**changes: Any) -> dict[str, Any]:
    header = {"format": FORMAT, "format_version": FORMAT_VERSION, "feature_version": 1,
              "features": [f.value for f in FEATURES], "kind": "gaussian_nb", "params": {},
              "meta": {}}  # fmt: skip
    header.update(changes)
    return header


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: p / "absent.npz", "does not exist"),
        (lambda p: (p / "junk.npz").write_bytes(b"\x00garbage" * 10) and p / "junk.npz",
         "corrupt"),
        (lambda p: _write_npz(p / "plain.npz", None, a=np.zeros(3)), "not a match model"),
        (lambda p: _write_npz(p / "old.npz", _header(format_version=FORMAT_VERSION + 1)),
         "format version"),
        (lambda p: _write_npz(p / "feat.npz", _header(features=["class", "color"])),
         "trained on features"),
        (lambda p: _write_npz(p / "kind.npz", _header(kind="forest")), "unknown match model kind"),
        (lambda p: _write_npz(p / "arrays.npz", _header()), "corrupt"),
    ],
)  # fmt: skip
def test_bad_model_files_fail_clearly(make: Any, message: str, tmp_path: Path) -> None:
    path = make(tmp_path)
    with pytest.raises(MatchModelError, match=message):
        load_model(path)


def test_shipped_model_tells_the_same_object_from_another() -> None:
    model = load_default_model()
    assert isinstance(model, MatchModel)
    assert model.meta["data"]["pairs"] >= 5000
    same = np.array([[0.9, 0.98, 0.99, 0.98, 0.9, 0.95]])  # seen just now, right there
    back = np.array([[0.8, 0.97, 0.99, 0.97, 0.0, 0.9]])  # back at its place after a while
    other = np.array([[0.0, 0.3, 0.5, 0.4, 0.9, 0.6]])  # another object
    twin = np.array([[0.9, 0.99, 0.82, 0.99, 0.9, 0.95]])  # a twin 20 cm away, both in view
    assert model.predict(same)[0]
    assert model.predict(back)[0]
    assert not model.predict(other)[0]
    assert not model.predict(twin)[0]


def test_a_mean_of_models_is_one_file_with_the_mean_probability(
    data: tuple[Any, Any, Any], tmp_path: Path
) -> None:
    X, y, X_new = data
    svm = export_model(make_classifier(ClassifierName.NU_SVM_HIK).fit(X, y))
    mlp = export_model(make_classifier(ClassifierName.MLP).fit(X, y))
    mean = load_model(mean_of([svm, mlp], [0.25, 0.75]).save(tmp_path / "mean.npz"))
    expected = 0.25 * svm.predict_proba(X_new) + 0.75 * mlp.predict_proba(X_new)
    np.testing.assert_allclose(mean.predict_proba(X_new), expected, atol=1e-12)
    np.testing.assert_array_equal(mean.predict(X_new), expected > 0.5)


@pytest.mark.parametrize(
    ("weights", "nested", "message"),
    [([0.5, 0.6], False, "do not fit"), ([1.0], False, "do not fit"), (None, True, "none of them")],
)
def test_a_mean_that_does_not_fit_is_refused(
    data: tuple[Any, Any, Any], weights: list[float] | None, nested: bool, message: str
) -> None:
    X, y, _ = data
    nb = export_model(make_classifier(ClassifierName.NAIVE_BAYES).fit(X, y))
    members = [mean_of([nb]), nb] if nested else [nb, nb]
    with pytest.raises(MatchModelError, match=message):
        mean_of(members, weights)

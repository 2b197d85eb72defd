"""Portable match models: fitted scikit-learn classifiers exported to arrays, saved with a version.

A :class:`MatchModel` holds what inference needs (support vectors and dual coefficients,
network weights, Gaussian moments, reference samples) and evaluates it with numpy, so that

* a saved model does not depend on the scikit-learn version that trained it, and loading
  one runs no pickled code (``.npz`` with ``allow_pickle=False``, plus a JSON header);
* scoring a frame's candidate pairs costs one small matrix product, not an estimator call.

File layout: a numpy ``.npz`` archive with the arrays of the model and ``__header__``, the
UTF-8 JSON header ``{format, format_version, feature_version, features, kind, params,
meta}``. :func:`load_model` raises :class:`~anchoring.matching.errors.MatchModelError` with
a clear message for a missing, corrupt or incompatible file.
"""

from __future__ import annotations

import json
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

from anchoring.matching import trees
from anchoring.matching.classifiers import histogram_intersection
from anchoring.matching.errors import MatchModelError, NotFittedError
from anchoring.matching.features import FEATURE_VERSION, FEATURES

FORMAT: Final = "anchoring-match-model"
FORMAT_VERSION: Final = 1
DEFAULT_MODEL: Final = "default_match_model.npz"
_HEADER: Final = "__header__"

Array = NDArray[np.float64]


class Kind:
    """Inference kinds a model can be exported to."""

    SVM = "svm"  # Σ α K(x, sv) + b with kernel "hik" or "rbf"
    MLP = "mlp"
    KNN = "knn"
    GAUSSIAN_NB = "gaussian_nb"
    LABEL_SPREADING = "label_spreading"
    TREES = "trees"  # gradient-boosted trees, optionally sigmoid-calibrated
    MEAN = "mean"  # the weighted mean of other models' P(match) (:func:`mean_of`)
    ALL: Final = ("svm", "mlp", "knn", "gaussian_nb", "label_spreading", "trees", "mean")


@dataclass(frozen=True, slots=True, eq=False)
class MatchModel:
    """A binary match classifier over similarity vectors, ready for inference.

    ``decision_function(X) > 0`` means *match*. For the SVMs it is the SVM margin; for the
    probabilistic models ``P(match) - 0.5``. Assignment maximises the summed decision values
    of the accepted pairs, which only needs them to be comparable within one model.

    Attributes:
        kind: one of :attr:`Kind.ALL`.
        params: scalar settings of the kind (kernel, gamma, k...).
        arrays: learned arrays (names depend on the kind).
        meta: provenance: classifier name, training data, metrics.
    """

    kind: str
    params: Mapping[str, Any]
    arrays: Mapping[str, NDArray[Any]]
    meta: Mapping[str, Any] = field(default_factory=dict)
    _hik: tuple[Array, Array, Array, Array] | None = field(default=None, init=False, repr=False)
    _members: tuple[MatchModel, ...] = field(default=(), init=False, repr=False)

    def __post_init__(self) -> None:
        if self.kind not in Kind.ALL:
            raise MatchModelError(f"unknown match model kind {self.kind!r}")
        if self.kind == Kind.MEAN:
            members = []
            for i, (kind, params) in enumerate(
                zip(self.params["kinds"], self.params["member_params"], strict=True)
            ):
                prefix = f"m{i}_"
                arrays = {
                    k[len(prefix) :]: v for k, v in self.arrays.items() if k.startswith(prefix)
                }
                members.append(MatchModel(kind, params, arrays))
            object.__setattr__(self, "_members", tuple(members))
        if self.kind == Kind.SVM and self.params.get("kernel") == "hik":
            object.__setattr__(
                self, "_hik", _hik_tables(self.arrays["support_vectors"], self.arrays["dual_coef"])
            )

    @property
    def name(self) -> str:
        return str(self.meta.get("classifier", self.kind))

    # -- inference -------------------------------------------------------------------------

    def decision_function(self, X: NDArray[np.floating]) -> Array:
        """Decision values of ``(n, 6)`` similarity vectors; ``(n,)``, > 0 = match."""
        X = _f64(X)
        if X.ndim != 2 or X.shape[1] != len(FEATURES):
            raise MatchModelError(
                f"expected (n, {len(FEATURES)}) similarity vectors, got {X.shape}"
            )
        if len(X) == 0:
            return np.zeros(0)
        X = self._scale(X)
        if self.kind == Kind.SVM:
            b = float(self.arrays["intercept"][0])
            if self._hik is not None:
                return _hik_decision(self._hik, X) + b
            sv = self.arrays["support_vectors"]
            K = np.exp(-float(self.params["gamma"]) * _sqdist(X, sv))
            return _f64(K @ self.arrays["dual_coef"] + b)
        return self.predict_proba(X, scaled=True) - 0.5

    def predict_proba(self, X: NDArray[np.floating], *, scaled: bool = False) -> Array:
        """``P(match)`` of ``(n, 6)`` vectors (SVMs: a logistic of the margin); ``(n,)``."""
        X = _f64(X)
        if self.kind == Kind.SVM:
            return 1.0 / (1.0 + np.exp(-2.0 * self.decision_function(X)))
        if not scaled:
            X = self._scale(X)
        if self.kind == Kind.MLP:
            h = X
            n_layers = int(self.params["layers"])
            for i in range(n_layers):
                h = h @ self.arrays[f"W{i}"] + self.arrays[f"b{i}"]
                if i < n_layers - 1:
                    h = np.maximum(h, 0.0)
            return _sigmoid(h[:, 0])
        if self.kind == Kind.KNN:
            ref = self.arrays["X"]
            k = int(self.params["k"])
            d = _sqdist(X, ref)
            nearest = np.argpartition(d, min(k, len(ref)) - 1, axis=1)[:, :k]
            return np.asarray(self.arrays["y"][nearest].mean(axis=1), dtype=np.float64)
        if self.kind == Kind.TREES:
            return trees.probabilities(dict(self.arrays), int(self.params["depth"]), X)
        if self.kind == Kind.MEAN:  # each member scales its own features
            weights = self.params["weights"]
            return _f64(
                sum(w * m.predict_proba(X) for w, m in zip(weights, self._members, strict=True))
            )
        if self.kind == Kind.GAUSSIAN_NB:
            theta, var, prior = self.arrays["theta"], self.arrays["var"], self.arrays["prior"]
            jll = np.log(prior)[None, :] - 0.5 * (
                np.sum(np.log(2.0 * np.pi * var), axis=1)[None, :]
                + (((X[:, None, :] - theta[None, :, :]) ** 2) / var[None, :, :]).sum(axis=2)
            )
            jll -= jll.max(axis=1, keepdims=True)
            p = np.exp(jll)
            return np.asarray(p[:, 1] / p.sum(axis=1), dtype=np.float64)
        # label spreading over a k-NN graph (or an RBF kernel) of its samples
        ref, dist = self.arrays["X"], self.arrays["label_distributions"]
        if self.params["kernel"] == "knn":
            k = int(self.params["k"])
            nearest = np.argpartition(_sqdist(X, ref), k - 1, axis=1)[:, :k]
            prob = dist[nearest].sum(axis=1)
        else:
            prob = np.exp(-float(self.params["gamma"]) * _sqdist(X, ref)) @ dist
        total = prob.sum(axis=1)
        return np.asarray(prob[:, 1] / np.where(total > 0, total, 1.0), dtype=np.float64)

    def predict(self, X: NDArray[np.floating]) -> NDArray[np.bool_]:
        """Match (True) or not, per ``(n, 6)`` similarity vector."""
        return self.decision_function(X) > 0.0

    def _scale(self, X: Array) -> Array:
        mean = self.arrays.get("scaler_mean")
        if mean is None:
            return X
        return _f64((X - mean) / self.arrays["scaler_scale"])

    # -- persistence -----------------------------------------------------------------------

    def header(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "feature_version": FEATURE_VERSION,
            "features": [f.value for f in FEATURES],
            "kind": self.kind,
            "params": dict(self.params),
            "meta": dict(self.meta),
        }

    def save(self, path: str | Path) -> Path:
        """Write the model to ``path`` (``.npz``); return the path.

        Raises:
            MatchModelError: the file cannot be written.
        """
        path = Path(path)
        header = np.frombuffer(json.dumps(self.header(), sort_keys=True).encode(), dtype=np.uint8)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            payload: dict[str, Any] = {_HEADER: header, **self.arrays}
            with path.open("wb") as fh:
                np.savez_compressed(fh, **payload)
        except OSError as exc:
            raise MatchModelError(f"cannot write the match model {path}: {exc}") from exc
        return path


def load_model(path: str | Path) -> MatchModel:
    """Read a model written by :meth:`MatchModel.save`.

    Raises:
        MatchModelError: the file is missing, is not a match model, is corrupt, or was made
            for another format version or feature set.
    """
    path = Path(path)
    if not path.is_file():
        raise MatchModelError(f"match model file {path} does not exist")
    try:
        with np.load(path, allow_pickle=False) as archive:
            if _HEADER not in archive.files:
                raise MatchModelError(f"{path} is not a match model (no header)")
            header = json.loads(bytes(archive[_HEADER]).decode())
            arrays = {k: archive[k] for k in archive.files if k != _HEADER}
    except MatchModelError:
        raise
    except (OSError, ValueError, zipfile.BadZipFile, EOFError, UnicodeDecodeError) as exc:
        raise MatchModelError(f"match model file {path} is corrupt: {exc}") from exc
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise MatchModelError(f"{path} is not a match model (format {header!r:.80})")
    if header.get("format_version") != FORMAT_VERSION:
        raise MatchModelError(
            f"match model {path} has format version {header.get('format_version')}, "
            f"this version reads {FORMAT_VERSION}: retrain it (python -m anchoring.matching.train)"
        )
    features = [f.value for f in FEATURES]
    if header.get("feature_version") != FEATURE_VERSION or header.get("features") != features:
        raise MatchModelError(
            f"match model {path} was trained on features {header.get('features')} "
            f"(version {header.get('feature_version')}), this version computes {features} "
            f"(version {FEATURE_VERSION}): retrain it"
        )
    try:
        model = MatchModel(
            str(header["kind"]), dict(header["params"]), arrays, dict(header.get("meta", {}))
        )
        model.decision_function(np.full((1, len(FEATURES)), 0.5))  # arrays fit the kind
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise MatchModelError(f"match model file {path} is corrupt: {exc!r}") from exc
    return model


def default_model_path() -> Path:
    """The match model shipped as project data (``anchoring/matching/data``)."""
    return Path(str(resources.files("anchoring.matching").joinpath("data", DEFAULT_MODEL)))


def load_default_model() -> MatchModel:
    """Load the shipped model.

    Raises:
        MatchModelError: it is missing or unreadable (re-create it with
            ``python -m anchoring.matching.train``).
    """
    return load_model(default_model_path())


def mean_of(
    models: Sequence[MatchModel],
    weights: Sequence[float] | None = None,
    meta: Mapping[str, Any] | None = None,
) -> MatchModel:
    """A model whose ``P(match)`` is the weighted mean of ``models``' (equal weights by
    default): one file, the members' arrays prefixed ``m0_``, ``m1_`` ….

    Raises:
        MatchModelError: no members, a member that is itself a mean, or weights that do not
            fit (one per member, non-negative, summing to 1).
    """
    if not models or any(m.kind == Kind.MEAN for m in models):
        raise MatchModelError("a mean needs one or more members, none of them a mean")
    w = [1.0 / len(models)] * len(models) if weights is None else [float(v) for v in weights]
    if len(w) != len(models) or min(w) < 0 or abs(sum(w) - 1.0) > 1e-9:
        raise MatchModelError(f"weights {w} do not fit {len(models)} members")
    arrays = {f"m{i}_{k}": v for i, m in enumerate(models) for k, v in m.arrays.items()}
    params = {
        "kinds": [m.kind for m in models],
        "member_params": [dict(m.params) for m in models],
        "weights": w,
    }
    return MatchModel(Kind.MEAN, params, arrays, dict(meta or {}))


# -- export from scikit-learn ----------------------------------------------------------------


def export_model(estimator: Any, meta: Mapping[str, Any] | None = None) -> MatchModel:
    """Export a fitted estimator of :func:`~anchoring.matching.classifiers.make_classifier`.

    Supported: ``NuSVC``/``SVC`` with the HIK or RBF kernel, ``MLPClassifier``,
    ``KNeighborsClassifier`` (uniform weights, Euclidean), ``GaussianNB``,
    ``SelfTrainingClassifier`` (its final estimator) and ``LabelSpreading``, each optionally
    behind a ``StandardScaler`` in a ``Pipeline``; ``HistGradientBoostingClassifier``, alone
    or in a sigmoid ``CalibratedClassifierCV`` (:mod:`anchoring.matching.trees`). Labels
    must be {0, 1}.

    Raises:
        NotFittedError: the estimator is not fitted.
        MatchModelError: the estimator is of a kind that cannot be exported.
    """
    from sklearn.calibration import CalibratedClassifierCV
    from sklearn.ensemble import HistGradientBoostingClassifier
    from sklearn.naive_bayes import GaussianNB
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.neural_network import MLPClassifier
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import StandardScaler
    from sklearn.semi_supervised import LabelSpreading, SelfTrainingClassifier
    from sklearn.svm import SVC, NuSVC

    from anchoring.matching.platt import PlattSvm

    arrays: dict[str, NDArray[Any]] = {}
    est = estimator
    if isinstance(est, HistGradientBoostingClassifier | CalibratedClassifierCV):
        classes = [int(c) for c in np.asarray(getattr(est, "classes_", [])).ravel()]
        if hasattr(est, "classes_") and classes != [0, 1]:
            raise MatchModelError(f"match labels must be 0 and 1, the estimator has {classes}")
        packed, tree_params = trees.pack(est)
        return MatchModel(Kind.TREES, tree_params, packed, dict(meta or {}))
    if isinstance(est, Pipeline):
        steps = [s for _, s in est.steps]
        if len(steps) != 2 or not isinstance(steps[0], StandardScaler):
            raise MatchModelError("only a StandardScaler followed by a classifier is exportable")
        scaler, est = steps
        if not hasattr(scaler, "mean_"):
            raise NotFittedError("the estimator is not fitted")
        arrays["scaler_mean"] = np.asarray(scaler.mean_, dtype=np.float64)
        arrays["scaler_scale"] = np.asarray(scaler.scale_, dtype=np.float64)
    if isinstance(est, SelfTrainingClassifier):
        if not hasattr(est, "estimator_"):
            raise NotFittedError("the estimator is not fitted")
        inner = export_model(est.estimator_)  # a PlattSvm exports as its SVM
        return MatchModel(inner.kind, inner.params, {**arrays, **inner.arrays}, dict(meta or {}))
    if isinstance(est, PlattSvm):
        if not hasattr(est, "svm_"):
            raise NotFittedError("the estimator is not fitted")
        est = est.svm_
    if not hasattr(est, "classes_"):
        raise NotFittedError("the estimator is not fitted")
    classes = [int(c) for c in np.asarray(est.classes_).ravel()]
    if classes != [0, 1]:
        raise MatchModelError(f"match labels must be 0 and 1, the estimator has {classes}")
    params: dict[str, Any]
    if isinstance(est, SVC | NuSVC):
        if est.kernel is histogram_intersection:
            params = {"kernel": "hik"}
        elif est.kernel == "rbf":
            params = {"kernel": "rbf", "gamma": float(est._gamma)}
        else:
            raise MatchModelError(f"SVM kernel {est.kernel!r} is not exportable")
        if callable(est.kernel):
            # scikit-learn keeps the training set of a callable kernel, not the vectors
            fit_x = est._BaseLibSVM__Xfit
            support = np.asarray(fit_x, dtype=np.float64)[est.support_]
        else:
            support = np.asarray(est.support_vectors_, dtype=np.float64)
        arrays["support_vectors"] = support
        arrays["dual_coef"] = np.asarray(est.dual_coef_, dtype=np.float64).ravel()
        arrays["intercept"] = np.asarray(est.intercept_, dtype=np.float64).ravel()
        kind = Kind.SVM
    elif isinstance(est, MLPClassifier):
        if est.activation != "relu" or est.out_activation_ != "logistic":
            raise MatchModelError("only ReLU MLPs with a logistic output are exportable")
        for i, (w, b) in enumerate(zip(est.coefs_, est.intercepts_, strict=True)):
            arrays[f"W{i}"] = np.asarray(w, dtype=np.float64)
            arrays[f"b{i}"] = np.asarray(b, dtype=np.float64)
        params = {"layers": len(est.coefs_)}
        kind = Kind.MLP
    elif isinstance(est, KNeighborsClassifier):
        if est.weights != "uniform" or est.effective_metric_ != "euclidean":
            raise MatchModelError("only uniform-weight Euclidean k-NN is exportable")
        arrays["X"] = np.asarray(est._fit_X, dtype=np.float64)
        arrays["y"] = np.asarray(est.classes_[est._y], dtype=np.float64)
        params = {"k": int(est.n_neighbors)}
        kind = Kind.KNN
    elif isinstance(est, GaussianNB):
        arrays["theta"] = np.asarray(est.theta_, dtype=np.float64)
        arrays["var"] = np.asarray(est.var_, dtype=np.float64)
        arrays["prior"] = np.asarray(est.class_prior_, dtype=np.float64)
        params = {}
        kind = Kind.GAUSSIAN_NB
    elif isinstance(est, LabelSpreading):
        arrays["X"] = np.asarray(est.X_, dtype=np.float64)
        arrays["label_distributions"] = np.asarray(est.label_distributions_, dtype=np.float64)
        if est.kernel == "knn":
            params = {"kernel": "knn", "k": int(est.n_neighbors)}
        elif est.kernel == "rbf":
            params = {"kernel": "rbf", "gamma": float(est.gamma)}
        else:
            raise MatchModelError(f"label spreading kernel {est.kernel!r} is not exportable")
        kind = Kind.LABEL_SPREADING
    else:
        raise MatchModelError(f"cannot export a {type(est).__name__}")
    return MatchModel(kind, params, arrays, dict(meta or {}))


def _hik_tables(sv: Array, alpha: Array) -> tuple[Array, Array, Array, Array]:
    """Per-feature tables that evaluate a HIK SVM in O(d log m) (Maji, Berg & Malik 2008).

    ``Σ_j α_j Σ_k min(x_k, s_jk) = Σ_k h_k(x_k)`` with
    ``h_k(v) = Σ_{s_jk ≤ v} α_j s_jk + v Σ_{s_jk > v} α_j``: with each feature's support
    values sorted, both sums are prefix sums looked up by binary search.

    Returns:
        sorted values ``(d, m)``, prefix sums of ``α s`` and of ``α`` ``(d, m + 1)``, and the
        total ``Σ α`` per feature ``(d,)``.
    """
    sv = np.asarray(sv, dtype=np.float64)
    alpha = np.asarray(alpha, dtype=np.float64)
    d = sv.shape[1]
    order = np.argsort(sv, axis=0, kind="stable")
    values = np.take_along_axis(sv, order, axis=0).T.copy()  # (d, m)
    a = alpha[order].T  # (d, m)
    zeros = np.zeros((d, 1))
    prefix_as = np.concatenate([zeros, np.cumsum(a * values, axis=1)], axis=1)
    prefix_a = np.concatenate([zeros, np.cumsum(a, axis=1)], axis=1)
    return values, prefix_as, prefix_a, prefix_a[:, -1].copy()


def _hik_decision(tables: tuple[Array, Array, Array, Array], X: Array) -> Array:
    values, prefix_as, prefix_a, total = tables
    out = np.zeros(len(X))
    for k in range(values.shape[0]):
        v = X[:, k]
        i = np.searchsorted(values[k], v, side="right")
        out += prefix_as[k, i] + v * (total[k] - prefix_a[k, i])
    return out


def _f64(X: Any) -> Array:
    return np.asarray(X, dtype=np.float64)


def _sqdist(X: Array, Y: Array) -> Array:
    d = (X * X).sum(axis=1)[:, None] + (Y * Y).sum(axis=1)[None, :] - 2.0 * (X @ Y.T)
    return np.asarray(np.maximum(d, 0.0), dtype=np.float64)


def _sigmoid(z: Array) -> Array:
    return np.asarray(0.5 * (1.0 + np.tanh(0.5 * z)), dtype=np.float64)

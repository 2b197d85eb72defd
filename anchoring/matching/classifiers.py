"""Learned match classifiers over the similarity vector (§4.4.3), as scikit-learn estimators.

Labels are 1 (the percept and the anchor are the same object: re-acquire) and 0 (not the
same). The supervised classifiers of the seed's Fig 4.9 and two semi-supervised learners
for few labels (Fig 4.10) — the seed used QN-S3VM and CPLE, which have no maintained Python
implementation; scikit-learn's self-training and label spreading take their place:

=================  ===========================================================================
name               estimator
=================  ===========================================================================
nu_svm_hik         ν-SVM, ν = 0.1, histogram-intersection kernel (features are in [0, 1])
svm_rbf            standardised features, C-SVM with an RBF kernel
mlp                standardised features, MLP with one hidden layer of 12 ReLU units
knn                standardised features, k-NN with k = 3
naive_bayes        Gaussian naive Bayes
hgb                gradient-boosted trees (``HistGradientBoostingClassifier``, 60 rounds of
                   trees of depth 3), sigmoid-calibrated on 3-fold
                   cross-validated scores (``CalibratedClassifierCV``, one final model)
self_training      self-training around the ν-SVM (HIK), margins made probabilities by a
                   logistic fit (Platt); unlabelled samples are labelled -1
label_spreading    standardised features, label spreading with a k-NN graph; unlabelled = -1
=================  ===========================================================================
"""

from __future__ import annotations

from enum import StrEnum
from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

UNLABELLED: Final = -1


class ClassifierName(StrEnum):
    NU_SVM_HIK = "nu_svm_hik"
    SVM_RBF = "svm_rbf"
    MLP = "mlp"
    KNN = "knn"
    NAIVE_BAYES = "naive_bayes"
    HGB = "hgb"
    SELF_TRAINING = "self_training"
    LABEL_SPREADING = "label_spreading"

    @property
    def semi_supervised(self) -> bool:
        return self in (ClassifierName.SELF_TRAINING, ClassifierName.LABEL_SPREADING)


SUPERVISED: Final = tuple(c for c in ClassifierName if not c.semi_supervised)
SEMI_SUPERVISED: Final = tuple(c for c in ClassifierName if c.semi_supervised)


def histogram_intersection(X: NDArray[np.floating], Y: NDArray[np.floating]) -> NDArray[np.float64]:
    """The histogram-intersection kernel ``K[i, j] = Σ_k min(X[i, k], Y[j, k])``.

    A valid (positive definite) kernel for non-negative features (Barla et al. 2003), which
    the similarities are.

    Args:
        X: ``(n, d)``; Y: ``(m, d)``.

    Returns:
        ``(n, m)`` float64.
    """
    X = np.asarray(X, dtype=np.float64)
    Y = np.asarray(Y, dtype=np.float64)
    out = np.zeros((X.shape[0], Y.shape[0]), dtype=np.float64)
    for k in range(X.shape[1]):  # d is small (6): a loop over features, vectorised over pairs
        out += np.minimum(X[:, k, None], Y[None, :, k])
    return out


def make_classifier(name: ClassifierName | str, *, random_state: int = 0) -> Any:
    """A fresh, unfitted estimator for ``name`` (see the module table).

    Raises:
        ValueError: ``name`` is not a :class:`ClassifierName`.
    """
    from sklearn.naive_bayes import GaussianNB
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.neural_network import MLPClassifier
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler
    from sklearn.semi_supervised import LabelSpreading, SelfTrainingClassifier
    from sklearn.svm import SVC, NuSVC

    kind = ClassifierName(name)
    if kind is ClassifierName.NU_SVM_HIK:
        return NuSVC(nu=0.1, kernel=histogram_intersection)
    if kind is ClassifierName.SVM_RBF:
        return make_pipeline(StandardScaler(), SVC(C=10.0, gamma="scale"))
    if kind is ClassifierName.MLP:
        return make_pipeline(
            StandardScaler(),
            MLPClassifier(
                hidden_layer_sizes=(12,), alpha=1e-3, max_iter=3000, random_state=random_state
            ),
        )
    if kind is ClassifierName.KNN:
        return make_pipeline(StandardScaler(), KNeighborsClassifier(n_neighbors=3))
    if kind is ClassifierName.NAIVE_BAYES:
        return GaussianNB()
    if kind is ClassifierName.HGB:
        from sklearn.calibration import CalibratedClassifierCV
        from sklearn.ensemble import HistGradientBoostingClassifier

        # 60 rounds of depth-3 trees: as accurate on the tune pairs as 200 rounds of 15-leaf
        # trees, at the ν-SVM's cost per call (docs/matching.md)
        trees = HistGradientBoostingClassifier(
            max_iter=60, max_depth=3, max_leaf_nodes=8, learning_rate=0.1, l2_regularization=1.0,
            early_stopping=False, random_state=random_state,
        )  # fmt: skip
        return CalibratedClassifierCV(trees, method="sigmoid", cv=3, ensemble=False)
    if kind is ClassifierName.SELF_TRAINING:
        from anchoring.matching.platt import PlattSvm

        return SelfTrainingClassifier(PlattSvm(nu=0.1), threshold=0.9, max_iter=10)
    return make_pipeline(
        StandardScaler(), LabelSpreading(kernel="knn", n_neighbors=7, alpha=0.2, max_iter=200)
    )


__all__ = [
    "SEMI_SUPERVISED",
    "SUPERVISED",
    "UNLABELLED",
    "ClassifierName",
    "histogram_intersection",
    "make_classifier",
]

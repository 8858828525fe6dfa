#!/usr/bin/python3
"""The minimum-distance-to-mean reference of issue 33, from numpy, scipy and scikit-learn
(Debian's packages), independent of sabci's code: the epochs and folds of mne_sessions.py, the OAS
covariances and the affine-invariant mean of ts_lr_reference.py (pyriemann's mean_riemann, to
1e-9), each class's mean from its training trials, and a test trial given the class whose mean is
nearest in the Riemannian distance sqrt(sum log² eig(M^-1/2 C M^-1/2)) (pyriemann's MDM); the
score is d²(C, M_first) - d²(C, M_second), positive nearer the second class (sabci's decision).

  mdm_reference.py --events 769=LHIM,770=RHIM [--repeats 10] SESSION...
prints JSON: {"accuracy": {"mean", "sd", "folds"}, "roc_auc": {...}, "trials": [...]}.
"""
import numpy as np
from scipy.linalg import eigvalsh

import mne_sessions
from ts_lr_reference import covariances, riemannian_mean, spd_function


def distance2(inv_half, c):
    return float(np.sum(np.log(eigvalsh(inv_half @ c @ inv_half)) ** 2))


def fold(x, y, train, test):
    covs = covariances(x)
    classes = np.unique(y[train])
    inv_halves = [spd_function(riemannian_mean(covs[train][y[train] == k]), lambda w: 1 / np.sqrt(w)) for k in classes]
    d = np.array([[distance2(h, c) for h in inv_halves] for c in covs[test]])
    predicted = classes[np.argmin(d, 1)]
    return float(np.mean(predicted == y[test])), d[:, 0] - d[:, 1], classes


if __name__ == "__main__":
    mne_sessions.run(__doc__, fold)

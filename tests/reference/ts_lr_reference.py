#!/usr/bin/python3
"""The tangent-space + logistic-regression reference of issue 18, from MNE and scikit-learn
(Debian's python3-mne, python3-sklearn), independent of sabci's code:

  the epochs and folds of mne_sessions.py; OAS covariances (sklearn.covariance.oas), the affine-invariant
  mean (pyriemann's mean_riemann), the log map at it (pyriemann's TangentSpace: upper triangle,
  off-diagonal entries x sqrt 2), LogisticRegression(C=1) fitted on each fold's training trials.

  ts_lr_reference.py --events 769=LHIM,770=RHIM [--repeats 10] SESSION...
prints JSON: {"accuracy": {"mean", "sd", "folds"}, "roc_auc": {...}, "trials": [...]}, folds in
order (session, repeat, fold), as `sabci-cli evaluate --json` lists them.
"""
import numpy as np
from scipy.linalg import eigh
from sklearn.covariance import oas
from sklearn.linear_model import LogisticRegression

import mne_sessions


def spd_function(c, f):
    w, v = eigh(c)
    return (v * f(w)) @ v.T


def riemannian_mean(covs, iterations=50):
    m = covs.mean(0)
    for _ in range(iterations):
        half, inv_half = spd_function(m, np.sqrt), spd_function(m, lambda w: 1 / np.sqrt(w))
        t = np.mean([spd_function(inv_half @ c @ inv_half, np.log) for c in covs], 0)
        m = half @ spd_function(t, np.exp) @ half
        if np.linalg.norm(t) < 1e-9:
            break
    return m


def tangent_space(covs, m):
    inv_half = spd_function(m, lambda w: 1 / np.sqrt(w))
    upper = np.triu_indices(m.shape[0])
    coef = np.where(upper[0] == upper[1], 1.0, np.sqrt(2))
    return np.array([spd_function(inv_half @ c @ inv_half, np.log)[upper] * coef for c in covs])


_covs = {}


def covariances(x):
    """each trial's OAS covariance, once per session"""
    if id(x) not in _covs:
        _covs.clear()
        _covs[id(x)] = np.array([oas(e.T)[0] for e in x])
    return _covs[id(x)]


def fold(x, y, train, test):
    covs = covariances(x)
    m = riemannian_mean(covs[train])
    lr = LogisticRegression(C=1.0, max_iter=1000).fit(tangent_space(covs[train], m), y[train])
    z = tangent_space(covs[test], m)
    return lr.score(z, y[test]), lr.decision_function(z), lr.classes_


if __name__ == "__main__":
    mne_sessions.run(__doc__, fold)

#!/usr/bin/python3
"""The CSP + LDA reference of issue 33, from MNE and scikit-learn (Debian's python3-mne,
python3-sklearn), independent of sabci's code: the epochs and folds of mne_sessions.py, then
mne.decoding.CSP(n_components=4, reg='ledoit_wolf', log=True) (class covariances of the
concatenated epochs, Ledoit-Wolf shrunk; the 4 filters whose generalised eigenvalues lie furthest
from 0.5; log mean power) and scikit-learn's LinearDiscriminantAnalysis() (its defaults: the SVD
solver, no shrinkage) fitted on each fold's training trials.

  csp_lda_reference.py --events 769=LHIM,770=RHIM [--repeats 10] SESSION...
prints JSON: {"accuracy": {"mean", "sd", "folds"}, "roc_auc": {...}, "trials": [...]}.
"""
from mne.decoding import CSP
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.pipeline import make_pipeline

import mne_sessions


def fold(x, y, train, test):
    clf = make_pipeline(CSP(n_components=4, reg="ledoit_wolf", log=True), LinearDiscriminantAnalysis())
    clf.fit(x[train], y[train])
    return clf.score(x[test], y[test]), clf.decision_function(x[test]), clf.classes_


if __name__ == "__main__":
    mne_sessions.run(__doc__, fold)

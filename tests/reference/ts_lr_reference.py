#!/usr/bin/python3
"""The tangent-space + logistic-regression reference of issue 18, from MNE and scikit-learn
(Debian's python3-mne, python3-sklearn), independent of sabci's code:

  each SESSION (FILE or FILE+FILE+...): MNE reads the recordings, band-passes 8-30 Hz with its IIR
  filter (4th-order Butterworth, forward and backward over the whole recording), cuts epochs
  0.5-3.5 s after the mapped cues; OAS covariances (sklearn.covariance.oas), the affine-invariant
  mean (pyriemann's mean_riemann), the log map at it (pyriemann's TangentSpace: upper triangle,
  off-diagonal entries x sqrt 2), LogisticRegression(C=1); StratifiedKFold(5, shuffle=True,
  random_state=r) for r in 0..repeats-1 (MOABB's within-session evaluation).

  ts_lr_reference.py --events 769=LHIM,770=RHIM [--repeats 10] SESSION...
prints JSON: {"accuracy": {"mean", "sd", "folds"}, "roc_auc": {...}, "trials": [...]}, folds in
order (session, repeat, fold), as `sabci-cli evaluate --json` lists them.
"""
import argparse
import json
import sys
import warnings

import mne
import numpy as np
from scipy.linalg import eigh
from sklearn.covariance import oas
from sklearn.linear_model import LogisticRegression
from sklearn.metrics import roc_auc_score
from sklearn.model_selection import StratifiedKFold

mne.set_log_level("ERROR")
warnings.filterwarnings("ignore")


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


def epochs(session, mapping):
    x, y = [], []
    for f in session.split("+"):
        raw = mne.io.read_raw_gdf(f, preload=True) if f.lower().endswith(".gdf") else mne.io.read_raw_edf(f, preload=True)
        raw.filter(8.0, 30.0, method="iir")
        events, ids = mne.events_from_annotations(raw)
        wanted = {label: ids[label] for label in mapping if label in ids}
        ep = mne.Epochs(raw, events, wanted, tmin=0.5, tmax=3.5, baseline=None, preload=True)
        code_to_class = {code: mapping[label] for label, code in wanted.items()}
        x.append(ep.get_data())
        y += [code_to_class[c] for c in ep.events[:, 2]]
    return np.concatenate(x), np.array(y)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--events", required=True)
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("sessions", nargs="+")
    a = ap.parse_args()
    mapping = dict(kv.split("=") for kv in a.events.split(","))
    acc, auc, trials = [], [], []
    for s in a.sessions:
        x, y = epochs(s, mapping)
        trials.append(len(y))
        covs = np.array([oas(e.T)[0] for e in x])
        classes = sorted(set(y))
        for r in range(a.repeats):
            for train, test in StratifiedKFold(5, shuffle=True, random_state=r).split(x, y):
                m = riemannian_mean(covs[train])
                lr = LogisticRegression(C=1.0, max_iter=1000).fit(tangent_space(covs[train], m), y[train])
                z = tangent_space(covs[test], m)
                acc.append(float(lr.score(z, y[test])))
                if len(classes) == 2:
                    auc.append(float(roc_auc_score(y[test] == lr.classes_[1], lr.decision_function(z))))
    out = {"trials": trials, "accuracy": {"mean": float(np.mean(acc)), "sd": float(np.std(acc, ddof=1)), "folds": acc}}
    if auc:
        out["roc_auc"] = {"mean": float(np.mean(auc)), "sd": float(np.std(auc, ddof=1)), "folds": auc}
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()

"""What the references in this folder share, independent of sabci's code: MNE reads each session's
recordings (FILE or FILE+FILE+...), band-passes 8-30 Hz with its IIR filter (4th-order Butterworth,
forward and backward over the whole recording) and cuts epochs 0.5-3.5 s after the mapped cues;
scikit-learn's StratifiedKFold(5, shuffle=True, random_state=r) for r in 0..repeats-1 (MOABB's
within-session evaluation); the JSON sabci's tests read, folds in order (session, repeat, fold), as
`sabci-cli evaluate --json` lists them."""
import argparse
import json
import sys
import warnings

import mne
import numpy as np
from sklearn.metrics import roc_auc_score
from sklearn.model_selection import StratifiedKFold

mne.set_log_level("ERROR")
warnings.filterwarnings("ignore")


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


def run(doc, evaluate_fold):
    """The command line of a reference: --events LABEL=CLASS,... [--repeats R] SESSION...;
    evaluate_fold(x, y, train, test) -> (accuracy, decision scores of the test trials, classes)."""
    ap = argparse.ArgumentParser(description=doc)
    ap.add_argument("--events", required=True)
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("sessions", nargs="+")
    a = ap.parse_args()
    mapping = dict(kv.split("=") for kv in a.events.split(","))
    acc, auc, trials = [], [], []
    for s in a.sessions:
        x, y = epochs(s, mapping)
        trials.append(len(y))
        for r in range(a.repeats):
            for train, test in StratifiedKFold(5, shuffle=True, random_state=r).split(x, y):
                accuracy, scores, classes = evaluate_fold(x, y, train, test)
                acc.append(float(accuracy))
                if len(classes) == 2:
                    auc.append(float(roc_auc_score(y[test] == classes[1], scores)))
    out = {"trials": trials, "accuracy": {"mean": float(np.mean(acc)), "sd": float(np.std(acc, ddof=1)), "folds": acc}}
    if auc:
        out["roc_auc"] = {"mean": float(np.mean(auc)), "sd": float(np.std(auc, ddof=1)), "folds": auc}
    json.dump(out, sys.stdout, indent=1)
    print()

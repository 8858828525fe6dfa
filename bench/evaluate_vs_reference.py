#!/usr/bin/python3
"""sabci-cli evaluate side by side with the MNE + scikit-learn references on the same folds
(issue 33): for each pipeline with a Python counterpart (ts-lr: tests/reference/ts_lr_reference.py,
csp: csp_lda_reference.py, mdm: mdm_reference.py), both run with --repeats 1 and --repeats R in this one run, alternately,
best of --runs; the time a repeat costs is (t(R) - t(1)) / (R - 1), start-up (reading, filtering)
cancelling out. Prints a table and, with --json, the figures; exit 1 when a fold's accuracy differs
from the reference's by more than `--max-differing` folds (ts-lr and mdm: the same models).

  bench/evaluate_vs_reference.py --cli build/default/app/cli/sabci-cli [--repeats 10] [--runs 3]
      [--data ../shared/data/eeg] [--session eegmmidb] [--jobs 1,2] [--json]
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REF = os.path.join(HERE, "..", "tests", "reference")
SESSIONS = {
    "eegmmidb": ("eegmmidb/S001R04.edf+eegmmidb/S001R08.edf", "T1=LHIM,T2=RHIM"),
    "eegmmidb-execution": ("eegmmidb/S001R03.edf+eegmmidb/S001R07.edf", "T1=LHIM,T2=RHIM"),
    "graz": ("graz/erds_sample.gdf", "769=LHIM,770=RHIM"),
}
PIPELINES = {"ts-lr": "ts_lr_reference.py", "csp": "csp_lda_reference.py", "mdm": "mdm_reference.py"}
SAME_MODEL = {"ts-lr", "mdm"}  # the reference's model: its folds must agree (csp: MNE's, another)


def timed(cmd):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    return dt, json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", required=True)
    ap.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data", "eeg"))
    ap.add_argument("--session", default="eegmmidb", choices=sorted(SESSIONS))
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--pipelines", default="ts-lr,csp,mdm")
    ap.add_argument("--max-differing", type=int, default=3)
    ap.add_argument("--jobs", default="1,2", help="sabci's --jobs, each measured (default 1,2)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    files, events = SESSIONS[a.session]
    inp = "+".join(os.path.join(a.data, f) for f in files.split("+"))
    rows, ok = [], True
    for p in a.pipelines.split(","):
        best = {}
        for _ in range(a.runs):
            for who in ["reference"] + ["sabci --jobs " + j for j in a.jobs.split(",")]:
                for reps in (1, a.repeats):
                    if who != "reference":
                        cmd = [a.cli, "evaluate", inp, "--events", events, "--pipelines", p, "--repeats", str(reps),
                               "--seed", "0", "--json", "--jobs", who.split()[-1]]
                    else:
                        cmd = ["/usr/bin/python3", os.path.join(REF, PIPELINES[p]), "--events", events, "--repeats",
                               str(reps), inp]
                    dt, out = timed(cmd)
                    if (who, reps) not in best or dt < best[(who, reps)][0]:
                        best[(who, reps)] = (dt, out)
        ref = best[("reference", a.repeats)][1]
        ref_per = (best[("reference", a.repeats)][0] - best[("reference", 1)][0]) / (a.repeats - 1)
        for j in a.jobs.split(","):
            who = "sabci --jobs " + j
            per = (best[(who, a.repeats)][0] - best[(who, 1)][0]) / (a.repeats - 1)
            ours = best[(who, a.repeats)][1]["pipelines"][p]
            ra, sa = ref["accuracy"]["folds"], ours["accuracy"]["per_fold"]
            differing = sum(abs(x - y) > 1e-9 for x, y in zip(ra, sa)) + abs(len(ra) - len(sa))
            row = {"pipeline": p, "session": a.session, "repeats": a.repeats, "jobs": int(j),
                   "reference_s": {"repeats_1": best[("reference", 1)][0], "repeats_n": best[("reference", a.repeats)][0],
                                   "per_repeat": ref_per},
                   "sabci_s": {"repeats_1": best[(who, 1)][0], "repeats_n": best[(who, a.repeats)][0], "per_repeat": per},
                   "speedup_per_repeat": ref_per / max(per, 1e-6),
                   "accuracy": {"reference": ref["accuracy"]["mean"], "sabci": ours["accuracy"]["mean"]},
                   "roc_auc": {"reference": ref["roc_auc"]["mean"], "sabci": ours["roc_auc"]["mean"]},
                   "folds": len(ra), "folds_differing": differing}
            if p in SAME_MODEL and differing > a.max_differing:
                ok = False
            rows.append(row)
    if a.json:
        json.dump(rows, sys.stdout, indent=1)
        print()
    else:
        print("%-6s %-9s %4s %12s %12s %9s   %-15s %-15s %s" % ("", "", "", "reference", "sabci", "", "accuracy", "ROC-AUC",
                                                             "folds"))
        print("%-6s %-9s %4s %12s %12s %9s   %-15s %-15s %s" % ("", "", "jobs", "s/repeat", "s/repeat", "speed-up",
                                                             "ref / sabci", "ref / sabci", "differing"))
        for r in rows:
            print("%-6s %-9s %4d %12.4f %12.4f %8.1fx   %.3f / %.3f   %.3f / %.3f   %d of %d" % (
                r["pipeline"], r["session"], r["jobs"], r["reference_s"]["per_repeat"], r["sabci_s"]["per_repeat"],
                r["speedup_per_repeat"], r["accuracy"]["reference"], r["accuracy"]["sabci"], r["roc_auc"]["reference"],
                r["roc_auc"]["sabci"], r["folds_differing"], r["folds"]))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Reference filter responses for tests/dsp, made once with SciPy (Debian python3-scipy 1.10).

Run: /usr/bin/python3 tests/data/dsp/make_fixtures.py > tests/data/dsp/scipy_filters.json
"""
import json

import numpy as np
from scipy import signal

designs = [
    {"name": "bandpass4_8_12_fs1000", "order": 4, "type": "bandpass", "fs": 1000.0, "f": [8.0, 12.0]},
    {"name": "bandpass4_1_100_fs1000", "order": 4, "type": "bandpass", "fs": 1000.0, "f": [1.0, 100.0]},
    {"name": "lowpass4_30_fs250", "order": 4, "type": "lowpass", "fs": 250.0, "f": [30.0]},
    {"name": "highpass2_1_fs160", "order": 2, "type": "highpass", "fs": 160.0, "f": [1.0]},
    {"name": "bandstop3_45_55_fs500", "order": 3, "type": "bandstop", "fs": 500.0, "f": [45.0, 55.0]},
]
n = 300
impulse = np.zeros(n)
impulse[0] = 1.0
step = np.ones(n)
t = np.arange(2000) / 1000.0
probe = np.sin(2 * np.pi * 10 * t) + 0.5 * np.sin(2 * np.pi * 40 * t + 0.3) + 0.8 * t + 0.2

out = {"designs": []}
for d in designs:
    wn = d["f"] if len(d["f"]) > 1 else d["f"][0]
    sos = signal.butter(d["order"], wn, btype=d["type"], fs=d["fs"], output="sos")
    b, a = signal.sos2tf(sos)
    entry = dict(d)
    entry.update(
        b=list(b), a=list(a),
        impulse=list(signal.sosfilt(sos, impulse)),
        step=list(signal.sosfilt(sos, step)),
    )
    if d["fs"] == 1000.0:
        entry["filtfilt_probe"] = list(signal.sosfiltfilt(sos, probe))
    out["designs"].append(entry)

b, a = signal.iirnotch(60.0, 30.0, fs=1000.0)
out["notch60_q30_fs1000"] = {"b": list(b), "a": list(a), "impulse": list(signal.lfilter(b, a, impulse))}
out["probe"] = list(probe)
print(json.dumps(out))

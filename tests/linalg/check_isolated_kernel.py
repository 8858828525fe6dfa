#!/usr/bin/python3
"""The AVX2 kernel's object (core/src/linalg/avx2/spd_avx2.cpp) must define no symbol the linker
could merge with, or bind in place of, one of the baseline program: every global or weak symbol it
defines is in its own namespaces (sabci::linalg::avx2, sabci_eigen_avx2 — Eigen renamed), or the
C++ runtime's personality reference (identical in every object). An inline function of the
standard library compiled for AVX2 and kept by the linker would run AVX2 instructions on a
processor without them.

  check_isolated_kernel.py OBJECT...
"""
import subprocess
import sys

ALLOWED_PREFIXES = ("sabci::linalg::avx2::", "sabci_eigen_avx2::")
ALLOWED = {"DW.ref.__gxx_personality_v0"}

bad = []
for obj in sys.argv[1:]:
    out = subprocess.run(["nm", "-C", "--defined-only", obj], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        parts = line.split(None, 2)
        if len(parts) < 3:
            continue
        kind, name = parts[1], parts[2]
        if not (kind.isupper() or kind in "uvw"):
            continue  # local
        if name in ALLOWED or name.startswith(ALLOWED_PREFIXES):
            continue
        # an instantiation for Eigen's renamed types (std::... <sabci_eigen_avx2::...>) is its own
        if "sabci_eigen_avx2::" in name and kind in "WVuvw":
            continue
        bad.append("%s: %s %s" % (obj, kind, name))
if bad:
    print("symbols the AVX2 kernel shares with the rest of the program:\n  " + "\n  ".join(bad))
    sys.exit(1)
print("the AVX2 kernel's %d object(s) define only their own symbols" % (len(sys.argv) - 1))

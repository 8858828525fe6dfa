#!/usr/bin/env python3
"""The layers of docs/architecture.md are enforced by the build (issue 28, item 6).

For every core module, with the very compile command the build uses for one of its sources
(compile_commands.json), a probe source is compiled that includes
  - a header of each module it declares (directly or through them): it must compile;
  - a header of a module it does not reach: it must fail, because that header is not found.
The modules and what each uses come from core/CMakeLists.txt (written to sabci_modules.txt).
"""
import json
import os
import shlex
import subprocess
import sys
import tempfile

build, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
uses = {}
for line in open(os.path.join(build, "sabci_modules.txt")):
    name, _, deps = line.strip().partition(":")
    uses[name] = [d for d in deps.split(",") if d]

def reach(m, seen=None):
    seen = set() if seen is None else seen
    for d in uses[m]:
        if d not in seen:
            seen.add(d)
            reach(d, seen)
    return seen

def header(m):
    d = os.path.join(source, "core", "include", "sabci", m)
    return "sabci/%s/%s" % (m, sorted(f for f in os.listdir(d) if f.endswith(".hpp"))[0])

commands = json.load(open(os.path.join(build, "compile_commands.json")))
def command_of(m):
    src = os.path.join(source, "core", "src", m) + os.sep
    for c in commands:
        if c["file"].startswith(src):
            return c
    return None  # headers only (cga): nothing of its own is compiled

def compiles(c, include):
    with tempfile.NamedTemporaryFile("w", suffix=".cpp", delete=False) as probe:
        probe.write('#include "%s"\nint sabci_layering_probe;\n' % include)
    args = shlex.split(c["command"]) if "command" in c else list(c["arguments"])
    # drop the output and the source, preprocess the probe
    out = []
    skip = False
    for a in args:
        if skip:
            skip = False
            continue
        if a in ("-o", "-MF", "-MT", "-MQ", "-c"):
            skip = a != "-c"
            continue
        if a == c["file"] or a.endswith(os.path.basename(c["file"])) or a in ("-MD", "-MMD"):
            continue
        out.append(a)
    # preprocessing is enough: an include that is not found fails there
    r = subprocess.run(out + ["-E", "-o", os.devnull, probe.name], cwd=c["directory"], capture_output=True, text=True)
    os.unlink(probe.name)
    return r.returncode == 0, r.stderr

failures = 0
checked = 0
for m in sorted(uses):
    c = command_of(m)
    if c is None:
        print("%-10s headers only: nothing compiled" % m)
        continue
    allowed = reach(m) | {m}
    for a in sorted(allowed):
        ok, err = compiles(c, header(a))
        checked += 1
        if not ok:
            failures += 1
            print("FAIL %s declares %s but cannot include %s:\n%s" % (m, a, header(a), err[-600:]))
    forbidden = [x for x in sorted(uses) if x not in allowed]
    for f in forbidden:
        ok, err = compiles(c, header(f))
        checked += 1
        if ok:
            failures += 1
            print("FAIL %s does not declare %s, yet includes %s" % (m, f, header(f)))
        elif "No such file" not in err and "file not found" not in err:
            failures += 1
            print("FAIL %s including %s failed for another reason:\n%s" % (m, header(f), err[-600:]))
    print("%-10s reaches %-80s refuses %s" % (m, ",".join(sorted(allowed - {m})) or "-", ",".join(forbidden) or "-"))
print("%d probes, %d failures" % (checked, failures))
if checked < len(uses):  # a probe per module at least, or this test says nothing
    print("FAIL too few probes: the compile commands were not found")
    failures += 1
sys.exit(1 if failures else 0)

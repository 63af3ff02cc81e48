#!/usr/bin/env python3
"""Where a build's template instantiations go (docs/development.md, "Shared instantiations").

  scripts/instantiation_counts.py steps <object>...   # integrator steps per object (nm)
  scripts/instantiation_counts.py trace <trace.json>  # per-scene templates in a clang -ftime-trace

steps: every RK4 / DormandPrince45 / GeneralizedAlpha step each object defines, keyed by its
(scene, solver) type; prints the repeated ones, then how many distinct pairs and instantiations.
trace: instantiations whose arguments name a Scene, summed by template (inclusive seconds, count).
"""
import collections
import json
import re
import subprocess
import sys


def steps(objects):
    uses = collections.defaultdict(list)
    for o in objects:
        out = subprocess.run(["nm", "-C", "--defined-only", o], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            m = re.search(r"integrators::(RK4|DormandPrince45|GeneralizedAlpha)<(.*)>::step\(", line)
            if m:
                uses[(m.group(1), m.group(2))].append(o.split("/")[-1].replace(".cpp.o", ""))
    total = sum(len(v) for v in uses.values())
    for (integrator, _), where in sorted(uses.items(), key=lambda kv: -len(kv[1])):
        if len(where) > 1:
            print(f"{len(where)} {integrator:16s} {' '.join(where)}")
    print(f"{len(uses)} distinct (scene, integrator) pairs, {total} instantiations, {total - len(uses)} repeats")


def trace(path):
    events = json.load(open(path))["traceEvents"]
    seconds, count = collections.Counter(), collections.Counter()
    for e in events:
        if e.get("ph") != "X" or e["name"] not in ("InstantiateFunction", "InstantiateClass"):
            continue
        detail = e.get("args", {}).get("detail", "")
        if "Scene<" not in detail:
            continue
        base = re.sub(r"<.*", "", detail)
        seconds[base] += e["dur"] / 1e6
        count[base] += 1
    for base, s in seconds.most_common(20):
        print(f"{s:7.2f} s {count[base]:5d}  {base}")


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in ("steps", "trace"):
        sys.exit(__doc__)
    steps(sys.argv[2:]) if sys.argv[1] == "steps" else trace(sys.argv[2])

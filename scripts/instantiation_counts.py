#!/usr/bin/env python3
"""Where a build's template instantiations go (docs/development.md, "Shared instantiations").

  scripts/instantiation_counts.py steps <object>...   # integrator steps per object (nm)
  scripts/instantiation_counts.py trace <trace.json>  # per-scene templates in a clang -ftime-trace
  scripts/instantiation_counts.py owners <trace.json> # Eigen's instantiation time by the flexcond code that triggers it

steps: every RK4 / DormandPrince45 / GeneralizedAlpha step each object defines, keyed by its
(scene, solver) type; prints the repeated ones, then how many distinct pairs and instantiations.
trace: instantiations whose arguments name a Scene, summed by template (inclusive seconds, count).
owners: every instantiation's exclusive time (minus the instantiations it triggers); Eigen's summed by
the nearest enclosing flexcond function or class template (loop helpers skipped), with the total.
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


def template_name(detail):
    """The template's qualified name without its arguments or parameters."""
    out, depth = "", 0
    for ch in re.sub(r"\(.*", "", detail):
        if ch == "<":
            depth += 1
        if depth == 0:
            out += ch
        if ch == ">":
            depth -= 1
    return out


def owners(path):
    events = [e for e in json.load(open(path))["traceEvents"]
              if e.get("ph") == "X" and e["name"] in ("InstantiateFunction", "InstantiateClass")]
    events.sort(key=lambda e: (e["ts"], -e["dur"]))
    names = [template_name(e.get("args", {}).get("detail", "")) for e in events]
    exclusive = [e["dur"] for e in events]
    owner = [None] * len(events)
    stack = []
    for i, e in enumerate(events):
        while stack and events[stack[-1]]["ts"] + events[stack[-1]]["dur"] <= e["ts"]:
            stack.pop()
        if stack:
            exclusive[stack[-1]] -= e["dur"]
        for j in reversed(stack):
            if names[j].startswith("flexcond") and "static_for" not in names[j] and "for_each" not in names[j]:
                owner[i] = names[j]
                break
        stack.append(i)
    eigen = collections.Counter()
    total = sum(exclusive) / 1e6
    for i, name in enumerate(names):
        if name.startswith("Eigen"):
            eigen[owner[i] or "(outside flexcond)"] += exclusive[i] / 1e6
    print(f"{total:7.2f} s of instantiation, {sum(eigen.values()):.2f} s of it Eigen's, triggered by:")
    for name, sec in eigen.most_common(20):
        print(f"{sec:7.2f} s  {name}")


if __name__ == "__main__":
    commands = {"steps": lambda a: steps(a), "trace": lambda a: trace(a[0]), "owners": lambda a: owners(a[0])}
    if len(sys.argv) < 3 or sys.argv[1] not in commands:
        sys.exit(__doc__)
    commands[sys.argv[1]](sys.argv[2:])

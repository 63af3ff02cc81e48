#!/usr/bin/env python3
"""Markdown table of per-unit build times from scripts/build_times.sh output.

  scripts/build_times_table.py results/build_times_test.txt                 # one build
  scripts/build_times_table.py before.txt after.txt                          # side by side

Each input line is "<wall s> <peak KiB> <object> [<CPU s>]" (scripts/tu_time.sh); units are
matched by their source file name. CPU seconds (user + system) are what a unit costs whatever
else runs; wall seconds depend on what shares the cores.
"""
import re
import sys


def read(path):
    units, header = {}, ""
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                header = line[1:].strip()
                continue
            parts = line.split()
            if len(parts) < 3:
                continue
            wall, kib, obj = float(parts[0]), int(parts[1]), parts[2]
            cpu = float(parts[3]) if len(parts) > 3 else float("nan")
            name = re.sub(r"\.o$", "", obj.split("/")[-1])
            units[name] = (wall, kib / 1024.0, cpu)
    return header, units


def fmt(v, digits=0):
    return "" if v != v else f"{v:.{digits}f}"


def main(argv):
    if len(argv) not in (2, 3):
        sys.exit(__doc__)
    runs = [read(p) for p in argv[1:]]
    for path, (header, units) in zip(argv[1:], runs):
        cpu = sum(u[2] for u in units.values() if u[2] == u[2])
        print(f"- `{path}`: {header}; {len(units)} units, {cpu:.0f} CPU s in all")
    print()
    if len(runs) == 1:
        units = runs[0][1]
        print("| unit | CPU s | wall s | peak MiB |\n|---|---|---|---|")
        for name, (wall, mib, cpu) in sorted(units.items(), key=lambda kv: -(kv[1][2] if kv[1][2] == kv[1][2] else kv[1][0])):
            print(f"| `{name}` | {fmt(cpu)} | {fmt(wall)} | {fmt(mib)} |")
        return
    (_, a), (_, b) = runs
    names = sorted(set(a) | set(b), key=lambda n: -max(a.get(n, (0, 0, 0))[2] or 0, b.get(n, (0, 0, 0))[2] or 0))
    print("| unit | before CPU s | before peak MiB | after CPU s | after peak MiB |\n|---|---|---|---|---|")
    for n in names:
        ba, bb = a.get(n), b.get(n)
        print(f"| `{n}` | {fmt(ba[2]) if ba else '-'} | {fmt(ba[1]) if ba else '-'} | "
              f"{fmt(bb[2]) if bb else '-'} | {fmt(bb[1]) if bb else '-'} |")


if __name__ == "__main__":
    main(sys.argv)

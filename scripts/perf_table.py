#!/usr/bin/env python3
"""Before/after tables of docs/performance.md from the Google Benchmark JSON of scripts/bench.sh
(results/bench_step.json) and scripts/bench_baseline.sh (results/bench_step_ef06030.json):
medians, in microseconds, with the ratio before/after. Usage: scripts/perf_table.py"""
import json, re, sys

def medians(path):
    out = {}
    try:
        data = json.load(open(path))
    except FileNotFoundError:
        return out
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median" or b.get("error_occurred"):
            continue
        name = b["run_name"]
        # one name for both sides: solver enum (before) and policy class (after)
        name = name.replace("Solver::conventional", "solvers::Conventional")
        name = name.replace("Solver::condensed_dense", "solvers::CondensedDense")
        name = name.replace("Solver::condensed_structured", "solvers::CondensedStructured")
        t = b["real_time"] * {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
        out[name] = (t, b)
    return out

after = medians(sys.argv[1] if len(sys.argv) > 1 else "results/bench_step.json")
before = medians(sys.argv[2] if len(sys.argv) > 2 else "results/bench_step_ef06030.json")

def row(label, name, extra=""):
    a = after.get(name)
    b = before.get(name)
    fa = f"{a[0]:.1f}" if a else "—"
    fb = f"{b[0]:.1f}" if b else "—"
    ratio = f"{b[0] / a[0]:.1f}×" if a and b else "—"
    gf = f"{a[1]['GFLOP/s']:.1f}" if a and "GFLOP/s" in a[1] else "—"
    if a and "evaluations" in a[1]:
        extra = (f"{a[1]['iterations']:.2f} it, {a[1]['evaluations']:.2f} ev, "
                 f"{a[1].get('kinematic_evaluations', 0):.2f} kin, {a[1]['factorizations']:.2f} fact")
        if b and "genalpha" in name:  # its counter replaces the JSON's own "iterations" field
            extra += f" (before {b[1]['iterations']:.2f} it)"
    print(f"| {label} | {fb} | {fa} | {ratio} | {gf} | {extra} |")

print("| benchmark | before [µs] | after [µs] | before / after | after GFLOP/s | per step |")
print("|---|---|---|---|---|---|")
for nm in (0, 4, 8, 16, 32):
    row(f"evaluate, 10 × {nm}", f"BM_evaluate<10, {nm}>")
    for s, lab in (("Conventional", "conventional"), ("CondensedDense", "condensed dense"),
                   ("CondensedStructured", "condensed structured")):
        row(f"evaluate + {lab} solve, 10 × {nm}", f"BM_evaluate_solve<10, {nm}, solvers::{s}>")
    row(f"generalized-alpha step 1 ms, 10 × {nm}", f"BM_genalpha_step<10, {nm}>")
    row(f"RK4 step, 10 × {nm}", f"BM_rk4_step<10, {nm}>")
row("GA, Newton matrix every iteration, 10 × 8", "BM_genalpha_step<10, 8, integrators::NewtonMatrix::per_iteration>")
row("GA, fresh projection masses, 10 × 8",
    "BM_genalpha_step<10, 8, integrators::NewtonMatrix::per_step, stabilization::ProjectionMasses::fresh>")
for n in (1, 30, 100):
    row(f"evaluate + structured solve, {n} × 8", f"BM_evaluate_solve<{n}, 8, solvers::CondensedStructured>")
for n in (1, 30, 100):
    row(f"generalized-alpha step, {n} × 8", f"BM_genalpha_step<{n}, 8>")

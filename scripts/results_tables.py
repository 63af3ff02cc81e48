#!/usr/bin/env python3
"""Tables of docs/results.md from the Google Benchmark JSON of scripts/bench.sh
(results/bench_step.json): medians in microseconds, one CSV per figure (results/fig2.csv,
growth.csv, integrators.csv, effects.csv, scalar.csv) for scripts/plot_results.gp, and the
markdown tables in results/results_tables.md, with the accuracy study's Pareto fronts when
results/accuracy_vs_time.csv is there. Usage: scripts/results_tables.py [json]"""
import csv, json, os, sys

path = sys.argv[1] if len(sys.argv) > 1 else "results/bench_step.json"
med = {}
for b in json.load(open(path))["benchmarks"]:
    if b.get("aggregate_name") != "median" or b.get("error_occurred"):
        continue
    t = b["real_time"] * {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b["time_unit"]]
    med[b["run_name"]] = (t, b)

def us(name):
    v = med.get(name)
    return v[0] if v else float("nan")

def counter(name, key):
    v = med.get(name)
    return v[1].get(key, float("nan")) if v else float("nan")

md = []
def table(title, header, rows):
    md.append(f"### {title}\n")
    md.append("| " + " | ".join(header) + " |")
    md.append("|" + "---|" * len(header))
    for r in rows:
        md.append("| " + " | ".join(r) + " |")
    md.append("")

def f(x, d=1):
    return "–" if x != x else f"{x:.{d}f}"

# Fig. 2: evaluate + solve versus modes, ten links.
solvers = [("dense", "solvers::Conventional"), ("sparse", "solvers::ConventionalSparse"),
           ("condensed_dense", "solvers::CondensedDense"), ("structured", "solvers::CondensedStructured")]
modes = [0, 2, 4, 8, 16, 32, 64]
with open("results/fig2.csv", "w") as out:
    out.write("modes,evaluate," + ",".join(s for s, _ in solvers) + "," + ",".join(s + "_gflops" for s, _ in solvers) + "\n")
    rows = []
    for n in modes:
        ev = us(f"BM_evaluate<10, {n}>")
        ts = [us(f"BM_evaluate_solve<10, {n}, {c}>") for _, c in solvers]
        gf = [counter(f"BM_evaluate_solve<10, {n}, {c}>", "GFLOP/s") for _, c in solvers]
        out.write(f"{n},{ev}," + ",".join(str(t) for t in ts) + "," + ",".join(str(g) for g in gf) + "\n")
        fl = [counter(f"BM_evaluate_solve<10, {n}, {c}>", "flops") for _, c in solvers]
        rows.append([str(n), f(ev, 2)] + [f"{f(t)} ({f(g, 2)})" for t, g in zip(ts, gf)] +
                    [f(ts[0] / ts[3]), f(ts[1] / ts[3])] +
                    [f"{fl[k]:.3g}" if fl[k] == fl[k] else "–" for k in (3, 1)])
    table("Fig. 2: one evaluation + solve, ten links, µs (achieved GFLOP/s)",
          ["modes", "evaluate", "conventional dense", "conventional sparse LU", "condensed dense (Eq. 1)",
           "condensed structured", "dense / structured", "sparse / structured", "structured flops", "sparse LU flops"],
          rows)

# Growth with the body count, 8 modes.
Ns = [1, 2, 5, 10, 20, 50, 100, 200]
with open("results/growth.csv", "w") as out:
    out.write("bodies,structured,sparse,dense,genalpha\n")
    rows = []
    for n in Ns:
        st = us(f"BM_evaluate_solve<{n}, 8, solvers::CondensedStructured>")
        sp = us(f"BM_evaluate_solve<{n}, 8, solvers::ConventionalSparse>")
        de = us(f"BM_evaluate_solve<{n}, 8, solvers::Conventional>")
        ga = us(f"BM_genalpha_step<{n}, 8>")
        out.write(f"{n},{st},{sp},{de},{ga}\n")
        rows.append([str(n), f(st), f(sp), f(de), f(ga), f(sp / st), f(st / n, 2)])
    table("Growth with the body count, 8 modes per link, µs",
          ["links", "eval + structured", "eval + sparse LU", "eval + dense", "GA step (1 ms)", "sparse / structured",
           "structured per link"], rows)

# Integrators: one step, ten links.
with open("results/integrators.csv", "w") as out:
    out.write("modes,genalpha,rk4,dopri5,dopri5_h,rk4_limit_note\n")
    rows = []
    for n in [0, 4, 8, 16, 32]:
        ga, rk, dp = us(f"BM_genalpha_step<10, {n}>"), us(f"BM_rk4_step<10, {n}>"), us(f"BM_dopri5_step<10, {n}>")
        h = counter(f"BM_dopri5_step<10, {n}>", "h_used")
        it = counter(f"BM_genalpha_step<10, {n}>", "iterations")
        out.write(f"{n},{ga},{rk},{dp},{h},\n")
        rows.append([str(n), f(ga), f(it, 2), f(rk), f(dp), f"{h:.3g}" if h == h else "–",
                     f(ga * 1e-6 / 1e-3, 4), f(dp * 1e-6 / h, 4) if h == h and h > 0 else "–"])
    table("One step of each integrator, ten links, µs",
          ["modes", "GA step (1 ms)", "Newton iterations", "RK4 step", "DOPRI5 step (rtol 1e-6)", "DOPRI5 accepted h [s]",
           "GA s per simulated s", "DOPRI5 s per simulated s"], rows)

# Effects: one evaluation and one GA step at 1 ms, ten links, 8 modes.
# The baseline is gravity alone from the same unit and harness as the effects (BM_*_effect_none).
base = us("BM_genalpha_effect_none")
effects = [("gravity only", "BM_evaluate_effect_none", "BM_genalpha_effect_none"),
           ("+ modal damping (2 %)", "BM_evaluate_effect_damping", "BM_genalpha_effect_damping"),
           ("+ spring-damper, tips of links 0 and 9", "BM_evaluate_effect_spring_damper", "BM_genalpha_effect_spring_damper"),
           ("+ velocity-dependent tip load (drag)", "BM_evaluate_effect_tip_load", "BM_genalpha_effect_tip_load"),
           ("+ geometric stiffening, every link", "BM_evaluate_effect_geometric_stiffening",
            "BM_genalpha_effect_geometric_stiffening"),
           ("inertia first order (no effect added)", None, "BM_genalpha_effect_inertia<InertiaCoupling::first_order, true>"),
           ("inertia constant", None, "BM_genalpha_effect_inertia<InertiaCoupling::constant, true>")]
with open("results/effects.csv", "w") as out:
    out.write("effect,us,delta_us\n")
    rows = []
    for label, ev, name in effects:
        t = us(name)
        out.write(f"\"{label}\",{t},{t - base}\n")
        rows.append([label, f(us(ev), 2) if ev else "–", f(t), f(100 * (t - base) / base), f(counter(name, "iterations"), 2)])
    table("Each effect's cost: one evaluation and one generalized-alpha step (1 ms), ten links, 8 modes, µs",
          ["scene", "evaluation", "GA step", "step difference %", "Newton iterations per step"], rows)

# float against double.
with open("results/scalar.csv", "w") as out:
    out.write("benchmark,modes,double,float\n")
    rows = []
    for kind, label in [("evaluate_solve", "eval + structured"), ("genalpha_step", "GA step")]:
        for n in [8, 16]:
            d, s = us(f"BM_scalar_{kind}<{n}, double>"), us(f"BM_scalar_{kind}<{n}, float>")
            out.write(f"{kind},{n},{d},{s}\n")
            rows.append([label, str(n), f(d), f(s), f(d / s, 2)])
    table("float against double, ten links, µs", ["benchmark", "modes", "double", "float", "double / float"], rows)

# The accuracy study's Pareto fronts (results/accuracy_vs_time.csv, written by accuracy_vs_time).
if os.path.exists("results/accuracy_vs_time.csv"):
    pts = list(csv.DictReader(open("results/accuracy_vs_time.csv")))
    for scene in sorted({p["scene"] for p in pts}, key=lambda x: x != "single"):
        mine = [p for p in pts if p["scene"] == scene]
        front = sorted((p for p in mine if p["pareto"] == "1"), key=lambda p: float(p["wall_per_sim_s"]))
        failed = {}
        for p in mine:
            if p["status"] != "ok":
                failed[p["status"]] = failed.get(p["status"], 0) + 1
        table(f"Pareto front, {scene} ({len(front)} of {len(mine)} configurations; failed: "
              + (", ".join(f"{n} {k}" for k, n in failed.items()) or "none") + ")",
              ["method", "modes", "integrator", "step / rtol", "tip error [m]", "frequency error", "energy error",
               "s per simulated s"],
              [[p["method"], p["modes"], p["integrator"], p["step"], f"{float(p['tip_error_m']):.2e}",
                f"{float(p['frequency_error']):.1e}", f"{float(p['energy_error']):.1e}",
                f"{float(p['wall_per_sim_s']):.4f}"] for p in front])

open("results/results_tables.md", "w").write("\n".join(md) + "\n")
print("\n".join(md))

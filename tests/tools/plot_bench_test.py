#!/usr/bin/env python3
"""tools/plot_bench.py draws every method its files name, known to it or not: a method it has
never heard of ("leapfrog") is in the work-precision, convergence and energy legends."""
import csv
import json
import os
import sys
import tempfile

sys.path.insert(0, sys.argv[1])
import plot_bench  # noqa: E402

legends = {}


def capture(fig, out_dir, name, svg=False):
    legend = fig.axes[0].get_legend()
    legends[name] = [t.get_text() for t in legend.get_texts()] if legend else []
    plot_bench.plt.close(fig)


plot_bench.save = capture
with tempfile.TemporaryDirectory() as d:
    fields = ["method", "dt", "steps", "force_evals", "work", "wall_s", "error_final", "error_l2",
              "blew_up"]
    with open(os.path.join(d, "accuracy.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(fields)
        for m in ("euler", "leapfrog"):
            for dt in (0.1, 0.05):
                w.writerow([m, dt, 10, 10, 10, 1e-3, dt, dt, 0])
    with open(os.path.join(d, "accuracy.json"), "w") as f:
        json.dump({"scene": "s.toml", "until": 1, "methods": ["euler", "leapfrog"],
                   "orders": {"euler": 1, "leapfrog": 2}}, f)
    plot_bench.accuracy(d)
    with open(os.path.join(d, "stability.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["method", "max_stable_dt", "omega", "theory_omega_h"])
        w.writerow(["euler", "", "1", ""])
        w.writerow(["leapfrog", "2", "1", "2"])
    with open(os.path.join(d, "energy.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["method", "dt", "time", "energy"])
        for m in ("euler", "leapfrog"):
            w.writerow([m, 0.1, 0, 1])
            w.writerow([m, 0.1, 1, 1.1])
    plot_bench.stability(d)
    with open(os.path.join(d, "sweep.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scene", "seed"] + fields)
        for m in ("euler", "leapfrog"):
            for seed in (1, 2):
                w.writerow(["s", seed, m, 0.1, 10, 10, 10, 1e-3, 0.1, 0.1, 0])
    plot_bench.sweep(d)

for chart in ("work_precision", "convergence", "energy", "sweep"):
    assert any(label.startswith("leapfrog") for label in legends[chart]), (chart, legends[chart])
print("leapfrog drawn in", sorted(legends))

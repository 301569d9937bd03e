#!/usr/bin/env python3
"""Charts for `flurry bench`, drawn from its CSV and JSON only, so they can be restyled freely.

    plot_bench.py accuracy DIR    # DIR/accuracy.csv, accuracy.json -> work_precision.png/.svg,
                                  #   convergence.png
    plot_bench.py stability DIR   # DIR/stability.csv, energy.csv -> stability.png, energy.png
    plot_bench.py cloth DIR       # DIR/cloth.csv -> cloth_work_precision.png/.svg
    plot_bench.py sweep DIR       # DIR/sweep.csv (`flurry farm gather`) -> sweep.png

Every PNG is 1200 x 750 px (8 x 5 in at 150 dpi), sized for a slide.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

SIZE_IN, DPI = (8, 5), 150


def method_styles(names):
    """A marker and a colour for each method name, in the order given: the names come from the
    files (accuracy.json's "methods", else the CSV's method column), so a new method is drawn
    without touching this script."""
    markers, colours = "osD^vP*Xh<>p", plt.get_cmap("tab10").colors
    return ({m: markers[i % len(markers)] for i, m in enumerate(names)},
            {m: colours[i % len(colours)] for i, m in enumerate(names)})


def names_in(data, listed=()):
    """The listed names, then any other method of the rows, in order of first appearance."""
    names = list(listed)
    for r in data:
        if r["method"] not in names:
            names.append(r["method"])
    return names


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def finite(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def save(fig, out_dir, name, svg=False, rect=None):
    """rect: the part of the figure the panels fill (tight_layout's), room left for a legend."""
    fig.tight_layout(rect=rect)
    fig.savefig(os.path.join(out_dir, name + ".png"), dpi=DPI)
    if svg:
        fig.savefig(os.path.join(out_dir, name + ".svg"))
    plt.close(fig)


def order_fit(orders, m):
    """accuracy.json's fit for method m: {"order", "dt_min", "dt_max", "points"}, or None. An
    older file's bare number is read as a fit over every run."""
    fit = orders.get(m)
    if isinstance(fit, (int, float)):
        return {"order": float(fit), "dt_min": 0.0, "dt_max": math.inf, "points": None}
    return fit


def work_precision(data, methods, until, scene, out_dir):
    """Error against wall time (the median of each point's repetitions) and against force
    evaluations (the machine-independent work), side by side."""
    markers, colours = method_styles(methods)
    errors = [finite(r["error_final"]) for r in data]
    worst = max([e for e in errors if e] or [1.0])
    fig, (wall, evals) = plt.subplots(1, 2, figsize=SIZE_IN, sharex=True)
    axes = ((wall, lambda r: max(float(r["wall_s"]) / until, 1e-9),
             "wall time per simulated second (s/s)"),
            (evals, lambda r: max(float(r["work"]), 1.0), "force evaluations (+ CG iterations)"))
    for ax, cost, label in axes:
        for m in methods:
            runs = [r for r in data if r["method"] == m]
            ok = [r for r in runs if r["blew_up"] == "0" and finite(r["error_final"])]
            ax.plot([max(float(r["error_final"]), 1e-16) for r in ok], [cost(r) for r in ok],
                    marker=markers[m], color=colours[m], label=m)
            bad = [r for r in runs if r not in ok]
            if bad:  # blown-up runs: crosses at the right edge, at their cost
                ax.scatter([worst * 5] * len(bad), [cost(r) for r in bad], marker="x", s=60,
                           color=colours[m])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("error at the final time (m)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    wall.legend(fontsize="small")
    fig.suptitle(f"Work against precision: {scene} (x: blew up)")
    save(fig, out_dir, "work_precision", svg=True)


def convergence(data, methods, orders, scene, out_dir):
    """Error against dt; the runs the order was fitted over filled, the others hollow."""
    markers, colours = method_styles(methods)
    fig, ax = plt.subplots(figsize=SIZE_IN)
    for m in methods:
        ok = [r for r in data if r["method"] == m and r["blew_up"] == "0" and finite(r["error_final"])]
        fit = order_fit(orders, m)
        label = f"{m} (order n/a)"
        if fit:
            label = f"{m} (order {fit['order']:.2f}"
            if fit["points"]:
                label += f", {fit['points']} runs, dt {fit['dt_min']:.3g}-{fit['dt_max']:.3g} s"
            label += ")"
        xs = [float(r["dt"]) for r in ok]
        ys = [max(float(r["error_final"]), 1e-16) for r in ok]
        ax.plot(xs, ys, color=colours[m], label=label)
        fitted = [bool(fit) and fit["dt_min"] * (1 - 1e-9) <= x <= fit["dt_max"] * (1 + 1e-9)
                  for x in xs]
        for x, y, f in zip(xs, ys, fitted):
            ax.plot([x], [y], marker=markers[m], color=colours[m],
                    markerfacecolor=colours[m] if f else "none")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time step dt (s)")
    ax.set_ylabel("error at the final time (m)")
    ax.set_title(f"Convergence: {scene} (hollow: not in the order's fit)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    save(fig, out_dir, "convergence")


def accuracy(out_dir):
    data = rows(os.path.join(out_dir, "accuracy.csv"))
    with open(os.path.join(out_dir, "accuracy.json")) as f:
        meta = json.load(f)
    until = float(meta["until"])
    scene = os.path.basename(meta["scene"])
    methods = [m for m in names_in(data, meta.get("methods", []))
               if any(r["method"] == m for r in data)]
    work_precision(data, methods, until, scene, out_dir)
    convergence(data, methods, meta.get("orders", {}), scene, out_dir)


def stability(out_dir):
    data = rows(os.path.join(out_dir, "stability.csv"))
    energy = rows(os.path.join(out_dir, "energy.csv"))
    methods = names_in(data + energy)
    _, colours = method_styles(methods)
    fig, ax = plt.subplots(figsize=SIZE_IN)
    names = [r["method"] for r in data]
    measured = [finite(r["max_stable_dt"]) for r in data]
    top = max([v for v in measured if v] or [1.0]) * 10
    heights = [v if v else top for v in measured]
    bars = ax.bar(names, heights, color=[colours.get(n, "grey") for n in names])
    for bar, v in zip(bars, measured):
        if not v:
            bar.set_hatch("//")
            ax.text(bar.get_x() + bar.get_width() / 2, top, "unbounded", ha="center", va="bottom")
    for i, r in enumerate(data):
        omega, theory = finite(r["omega"]), finite(r["theory_omega_h"])
        if omega and theory:
            ax.plot([i - 0.4, i + 0.4], [theory / omega] * 2, color="black", linewidth=2,
                    label="theory (w h limit)" if i == names.index(r["method"]) and i == 0 else None)
            ax.plot([i - 0.4, i + 0.4], [theory / omega] * 2, color="black", linewidth=2)
    ax.set_yscale("log")
    ax.set_ylabel("largest stable dt (s)")
    ax.set_title("Stability: largest stable time step (black bars: theory)")
    ax.tick_params(axis="x", rotation=20)
    ax.grid(True, axis="y", which="both", alpha=0.3)
    save(fig, out_dir, "stability")

    fig, ax = plt.subplots(figsize=SIZE_IN)
    values = [finite(r["energy"]) for r in energy]
    positive = all(v is None or v > 0 for v in values)
    dt = energy[0]["dt"] if energy else "?"
    for m in methods:
        pts = [(float(r["time"]), finite(r["energy"])) for r in energy if r["method"] == m]
        pts = [(t, e) for t, e in pts if e is not None]
        if pts:
            ax.plot([t for t, _ in pts], [e for _, e in pts], color=colours[m], label=m)
    if positive:
        ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("energy: kinetic + elastic + gravitational (J)")
    ax.set_title(f"Energy over time, every method at dt = {float(dt):.3g} s")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    save(fig, out_dir, "energy")


def cloth_family(setting):
    """The solver a cloth setting belongs to: its name less the trailing count or tolerance."""
    for family in ("local_global_tol", "chebyshev_tol", "lbfgs_tol", "multigrid_tol",
                   "local_global", "chebyshev", "lbfgs", "multigrid", "newton_cg", "newton"):
        if setting.startswith(family):
            return family
    return setting


def cloth(out_dir):
    """ms a step against the error from the converged implicit Euler solution (left) and from the
    small-dt reference (right), one panel row per case; each iteration series joined by a line,
    the 1 mm goal dashed."""
    data = rows(os.path.join(out_dir, "cloth.csv"))
    cases = names_in([{"method": r["case"]} for r in data])
    families = names_in([{"method": cloth_family(r["setting"])} for r in data])
    markers, colours = method_styles(families)
    fig, axes = plt.subplots(len(cases), 2, figsize=(SIZE_IN[0], SIZE_IN[1]), squeeze=False)
    for row, case in zip(axes, cases):
        runs = [r for r in data if r["case"] == case]
        for ax, column, label in ((row[0], "error_converged_m", "from converged implicit Euler"),
                                  (row[1], "error_small_dt_m", "from small-dt reference")):
            for fam in families:
                pts = [(max(float(r[column]), 1e-12), float(r["ms_per_step"]))
                       for r in runs if cloth_family(r["setting"]) == fam]
                if pts:
                    ax.plot(*zip(*pts), marker=markers[fam], color=colours[fam], label=fam)
            ax.axvline(1e-3, linestyle="--", color="grey", linewidth=1)
            ax.set_xscale("log")
            ax.set_yscale("log")
            # Every setting is about as far from the small-dt reference (implicit Euler's own
            # error): labelled minor ticks over so narrow a range overprint each other.
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_xlabel(f"max position error after the run (m),\n{label}", fontsize="small")
            ax.set_ylabel(f"{case}: ms a step", fontsize="small")
            ax.grid(True, which="both", alpha=0.3)
    # One legend beside the panels, not over the points of the first.
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.suptitle("Cloth solvers: time a step against error (dashed: 1 mm)")
    fig.legend(handles, labels, loc="center right", fontsize="x-small")
    save(fig, out_dir, "cloth_work_precision", svg=True, rect=(0, 0, 0.82, 1))


def sweep(out_dir):
    """A farm sweep's runs (`flurry farm gather`'s sweep.csv): error against dt, one panel a
    scene, one line a method through the median over the seeds, each seed's run a dot."""
    data = rows(os.path.join(out_dir, "sweep.csv"))
    scenes = names_in([{"method": r["scene"]} for r in data])
    methods = names_in(data)
    markers, colours = method_styles(methods)
    columns = min(3, max(1, len(scenes)))
    grid = (len(scenes) + columns - 1) // columns
    fig, axes = plt.subplots(grid, columns, figsize=SIZE_IN, squeeze=False)
    for ax, scene in zip([a for line in axes for a in line], scenes):
        for m in methods:
            runs = [r for r in data if r["scene"] == scene and r["method"] == m
                    and r["blew_up"] == "0" and finite(r["error_final"])]
            by_dt = {}
            for r in runs:
                by_dt.setdefault(float(r["dt"]), []).append(max(float(r["error_final"]), 1e-16))
            if not by_dt:
                continue
            dts = sorted(by_dt)
            medians = [sorted(by_dt[d])[len(by_dt[d]) // 2] for d in dts]
            ax.plot(dts, medians, marker=markers[m], color=colours[m], label=m)
            for d in dts:
                ax.scatter([d] * len(by_dt[d]), by_dt[d], s=8, color=colours[m], alpha=0.5)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(scene, fontsize="small")
        ax.set_xlabel("time step dt (s)", fontsize="small")
        ax.set_ylabel("error at the final time (m)", fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
    for ax in [a for line in axes for a in line][len(scenes):]:
        ax.set_visible(False)
    axes[0][0].legend(fontsize="x-small")
    fig.suptitle(f"Sweep: {len(data)} runs (lines: median over the seeds)")
    save(fig, out_dir, "sweep")


if __name__ == "__main__":
    kinds = {"accuracy": accuracy, "stability": stability, "cloth": cloth, "sweep": sweep}
    if len(sys.argv) != 3 or sys.argv[1] not in kinds:
        sys.exit(__doc__)
    kinds[sys.argv[1]](sys.argv[2])

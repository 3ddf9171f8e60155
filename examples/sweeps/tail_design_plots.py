"""Heat maps, Pareto fronts and the summary of the tail-design study.

    python examples/sweeps/tail_design_plots.py RESULTS_DIR [--fmu FMU] [--docs docs/tail_design]

Reads RESULTS_DIR/results.parquet (from `python -m biofish_sweep run
examples/sweeps/tail_design.toml --out RESULTS_DIR`), runs the seed's design
(K = 80, D = 2.6) through the same cases in-process for the comparison, writes
PNG figures and summary.csv into the docs folder and prints the tables of
docs/tail_design.md. Needs matplotlib (`pip install ./python[plots]`).
"""

from __future__ import annotations

import argparse
import csv
import math
import pathlib
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
import pyarrow.parquet as pq  # noqa: E402

from biofish_sweep import load, parse, run_in_process  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
SPEC = ROOT / "examples" / "sweeps" / "tail_design.toml"
SEED = {"tail_stiffness": 80.0, "tail_damping": 2.6}
F_STROKE = 1.0  # Hz
# First natural frequency of the tail in water at K = 80, Hz: with the body held
# (biofish::body::tail_modes_in_water, tests/body_vehicle.rs) and with the body
# free at 1 m/s (free decay, examples/sweeps/tail_frequency.py). Both scale as sqrt(K).
F_TAIL_80 = 0.98
F_TAIL_80_FREE = 1.9

# (case, metric, label, better): the heat maps.
MAPS = [
    ("fast_start", "speed_2_25", "fast start: speed at 2.25 s [m/s]", "max"),
    ("fast_start", "energy", "fast start: energy to 2.25 s [J]", "min"),
    ("turn_5s", "radius", "turn at 30° tail root: radius (3–5 s) [m]", "min"),
    ("swim", "speed", "swimming, 30° at 1 Hz: speed [m/s]", "max"),
    ("swim", "cot", "swimming: cost of transport E/(m d) [J/(kg·m)]", "min"),
]


def f_ratio(k: float) -> float:
    """The tail's first natural frequency over the stroke frequency."""
    return F_TAIL_80 * math.sqrt(k / 80.0) / F_STROKE


def pareto(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Indices of the points not dominated when maximising a and minimising b."""
    idx = []
    for i in range(len(a)):
        if not (np.isfinite(a[i]) and np.isfinite(b[i])):
            continue
        dominated = np.any((a >= a[i]) & (b <= b[i]) & ((a > a[i]) | (b < b[i])))
        if not dominated:
            idx.append(i)
    return np.array(sorted(idx, key=lambda i: a[i]), dtype=int)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("results", type=pathlib.Path)
    ap.add_argument("--fmu", default=str(ROOT / "target" / "fmu" / "BioFish.fmu"))
    ap.add_argument("--docs", type=pathlib.Path, default=ROOT / "docs" / "tail_design")
    args = ap.parse_args()
    args.docs.mkdir(parents=True, exist_ok=True)
    rows = pq.read_table(args.results / "results.parquet").to_pylist()
    sweep = load(SPEC)
    ks = sorted({r["param.tail_stiffness"] for r in rows})
    ds = sorted({r["param.tail_damping"] for r in rows})

    # The seed's design through the same cases.
    seed: dict[str, dict[str, float]] = {}
    for case in sweep.cases:
        doc = {"grid": {k: [v] for k, v in SEED.items()}, "stop_time": case.stop_time,
               "parameters": dict(case.parameters), "maneuver": case.maneuver.__dict__ if case.maneuver else None,
               "metrics": {k: dict(v) for k, v in case.metrics.items()}, "timeout": case.timeout}
        r = run_in_process(parse(doc).points()[0], args.fmu)
        seed[case.name] = {k.removeprefix("metric."): v for k, v in r.items() if k.startswith("metric.")}

    def grid(case: str, metric: str) -> np.ndarray:
        g = np.full((len(ds), len(ks)), np.nan)
        for r in rows:
            if r["case"] == case and r["status"] == "ok":
                g[ds.index(r["param.tail_damping"]), ks.index(r["param.tail_stiffness"])] = r[f"metric.{metric}"]
        return g

    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    for ax, (case, metric, label, better) in zip(axes.flat, MAPS):
        g = grid(case, metric)
        cmap = "viridis" if better == "max" else "viridis_r"
        m = ax.pcolormesh(ks, ds, g, shading="nearest", cmap=cmap)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("tail stiffness K [N·m/rad]")
        ax.set_ylabel("tail damping D [N·m·s/rad]")
        ax.set_title(label, fontsize=10)
        fig.colorbar(m, ax=ax)
        ax.plot(SEED["tail_stiffness"], SEED["tail_damping"], "r*", ms=14, label="seed K=80, D=2.6")
        j = np.nanargmax(g) if better == "max" else np.nanargmin(g)
        ax.plot(ks[j % len(ks)], ds[j // len(ks)], "wo", mec="k", ms=9, label="best")
        top = ax.secondary_xaxis("top", functions=(lambda k: F_TAIL_80 * np.sqrt(np.maximum(k, 1e-9) / 80.0),
                                                   lambda f: 80.0 * (np.maximum(f, 1e-9) / F_TAIL_80) ** 2))
        top.set_xticks([0.2, 0.5, 1.0, 2.0, 3.0])
        top.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        top.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        top.set_xlabel("f₁ / f_stroke (f₁ with the body held)", fontsize=8)
        ax.legend(fontsize=7, loc="lower left")
    failed = [(r["case"], r["param.tail_stiffness"], r["param.tail_damping"]) for r in rows if r["status"] != "ok"]
    ax = axes.flat[5]
    ax.axis("off")
    ax.text(0.0, 0.9, f"{len(rows)} runs, {len(failed)} failed (blank cells)\n"
            f"tail first mode in water f₁ = {F_TAIL_80} Hz·√(K/80) with the body held\n"
            f"(mass matrix), ≈ {F_TAIL_80_FREE} Hz·√(K/80) with the body free at 1 m/s\n"
            "(free decay); stroke 1 Hz. Red star: the seed's K = 80, D = 2.6;\n"
            "white circle: the best grid point.", va="top", fontsize=9)
    fig.tight_layout()
    fig.savefig(args.docs / "heatmaps.png", dpi=70)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for ax, (case, fa, fb, la, lb) in zip(axes, [
        ("fast_start", "speed_2_25", "energy", "speed at 2.25 s [m/s]", "energy [J]"),
        ("swim", "speed", "cot", "swimming speed [m/s]", "cost of transport [J/(kg·m)]"),
    ]):
        sel = [r for r in rows if r["case"] == case and r["status"] == "ok"]
        a = np.array([r[f"metric.{fa}"] for r in sel])
        b = np.array([r[f"metric.{fb}"] for r in sel])
        k = np.array([r["param.tail_stiffness"] for r in sel])
        sc = ax.scatter(a, b, c=np.log10(k), s=14, cmap="plasma")
        front = pareto(a, b)
        ax.plot(a[front], b[front], "k-", lw=1.2, label="Pareto front")
        ax.plot(seed[case][fa], seed[case][fb], "r*", ms=14, label="seed K=80, D=2.6")
        ax.set_xlabel(la)
        ax.set_ylabel(lb)
        ax.legend(fontsize=8)
        fig.colorbar(sc, ax=ax, label="log10 K")
    fig.tight_layout()
    fig.savefig(args.docs / "pareto.png", dpi=70)

    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    metric_names = sorted({k for r in rows for k in r if k.startswith("metric.")})
    with open(args.docs / "summary.csv", "w", newline="") as f:
        f.write(f"# tail-design study: examples/sweeps/tail_design.toml, biofish_sweep on a 2-worker LocalCluster,"
                f" commit {commit}, BioFish.fmu sha256 {rows[0]['fmu_sha256'][:16]}\n")
        w = csv.writer(f)
        w.writerow(["case", "tail_stiffness", "tail_damping", "status", "error", "seconds"] + metric_names)
        for r in sorted(rows, key=lambda r: (r["case"], r["param.tail_stiffness"], r["param.tail_damping"])):
            w.writerow([r["case"], f"{r['param.tail_stiffness']:.6g}", f"{r['param.tail_damping']:.6g}", r["status"],
                        r["error"][:160], f"{r['seconds']:.3f}"]
                       + [("" if r.get(m) is None else f"{r[m]:.6g}") for m in metric_names])

    for case, fa, fb in [("fast_start", "speed_2_25", "energy"), ("swim", "speed", "cot")]:
        sel = [r for r in rows if r["case"] == case and r["status"] == "ok"]
        a = np.array([r[f"metric.{fa}"] for r in sel])
        b = np.array([r[f"metric.{fb}"] for r in sel])
        print(f"Pareto front {case} ({fa} up, {fb} down):")
        for i in pareto(a, b):
            print(f"  K = {sel[i]['param.tail_stiffness']:.3g}, D = {sel[i]['param.tail_damping']:.3g}: "
                  f"{fa} {a[i]:.4g}, {fb} {b[i]:.4g}")
    print("seed design:", {c: {k: round(v, 4) for k, v in m.items()} for c, m in seed.items()})
    for case, metric, label, better in MAPS:
        g = grid(case, metric)
        j = np.nanargmax(g) if better == "max" else np.nanargmin(g)
        k, d = ks[j % len(ks)], ds[j // len(ks)]
        print(f"best {label}: {g.flat[j]:.4g} at K = {k:.3g}, D = {d:.3g} (f1/fs = {f_ratio(k):.2f}); "
              f"seed {seed[case][metric]:.4g}")
    for case in ("fast_start", "turn", "turn_5s", "swim"):
        n = sum(1 for r in rows if r["case"] == case and r["status"] != "ok")
        print(f"{case}: {n} failed", sorted({r['error'][:90] for r in rows if r['case'] == case and r['status'] != 'ok'})[:3])
    per = {c: [r["seconds"] for r in rows if r["case"] == c] for c in ("fast_start", "turn", "turn_5s", "swim")}
    print("seconds per point (median, sum):", {c: (round(float(np.median(v)), 3), round(float(np.sum(v)), 1))
                                               for c, v in per.items()})


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The production time step's evidence (docs/MODEL.md, "Time step"), from scripts/timestep-study.

    /usr/bin/python3 scripts/timestep_compare.py [--runs DIR] [--table docs/data/timestep-study.csv]

With --runs, reads every analysed run DIR/{full,pair}_d*_s*_f*/analysis and the ARKODE comparisons
DIR/loaded_*.compare.json, and writes the table (one row per run; the comparisons beside it as
TABLE-compare.csv), each with its units in TABLE-columns.csv. Without --runs, reads the committed
table. Prints, as markdown:
  - the ARKODE comparison of loaded packings: contact-force and sigma_yy deviations at each dt;
  - paired: each packing cycled at 0.1 against the same packing at 0.02, mean relative difference
    and its standard error over the packings;
  - ensembles: the whole protocol at each dt, all runs of a dt pooled (full and pair routes),
    relative difference of the means with the standard error of the difference.
K_at_stress is Eq. (1) on the last cycle's loading branch at sigma_yy = 5 GPa.
"""
import argparse
import csv
import glob
import json
import math
import os

K_STRESS = 5.0e9  # [Pa]
QUANTITIES = ["K_peak", "K_at_stress", "Z", "porosity", "xi_av_over_Rav"]
PRODUCTION, PAPER = 0.1, 0.02


# The units of the tables' columns, written beside each as TABLE-columns.csv (column,unit,
# description), as the analyzer does for its CSV tables.
UNITS = {"route": "-", "delta": "1", "seed": "1", "step_fraction": "1", "K_peak": "Pa", "K_at_stress": "Pa",
         "Z": "1", "porosity": "1", "xi_av_over_Rav": "1", "contacts": "1", "force_deviation": "1",
         "sigma_yy_deviation": "1", "position_deviation": "1"}


def cell(v):
    """A CSV cell as a number: an empty field is a missing value (NaN)."""
    return float(v) if v.strip() else math.nan


def k_at(run, stress):
    """K on the last analysed cycle's loading branch at sigma_yy = stress (linear interpolation)."""
    with open(os.path.join(run, "analysis", "modulus", "curves.csv")) as f:
        rows = list(csv.reader(f))
    data = [dict(zip(rows[0], map(cell, r))) for r in rows[1:]]
    last = max(r["cycle"] for r in data)
    branch = [r for r in data if r["cycle"] == last and r["branch"] == 1]
    for a, b in zip(branch, branch[1:]):
        if a["sigma_yy"] <= stress <= b["sigma_yy"] and b["sigma_yy"] > a["sigma_yy"]:
            return a["K"] + (b["K"] - a["K"]) * (stress - a["sigma_yy"]) / (b["sigma_yy"] - a["sigma_yy"])
    return math.nan


def read_runs(runs_dir):
    out = []
    for run in sorted(glob.glob(os.path.join(runs_dir, "*_d*_s*_f*"))):
        if not os.path.isdir(run) or not os.path.exists(os.path.join(run, "analysis", "summary.json")):
            continue
        route, d, s, f = os.path.basename(run).split("_")
        sec = json.load(open(os.path.join(run, "analysis", "summary.json")))["sections"]
        out.append(dict(route=route, delta=float(d[1:]), seed=int(s[1:]), step_fraction=float(f[1:]),
                        K_peak=sec["modulus"]["K_peak"]["value"], K_at_stress=k_at(run, K_STRESS),
                        Z=sec["packing"]["Z"]["value"], porosity=sec["packing"]["porosity"]["value"],
                        xi_av_over_Rav=sec["packing"]["xi_av_over_Rav"]["value"]))
    return out


def read_compares(runs_dir):
    out = []
    for path in sorted(glob.glob(os.path.join(runs_dir, "loaded_*.compare.json"))):
        d = json.load(open(path))
        verlet = next(r for r in d["runs"] if r["name"] == "verlet dt")
        delta = float(os.path.basename(path).split("_")[1][1:])
        out.append(dict(delta=delta, step_fraction=round(d["dt_over_contact_time"], 6), contacts=d["contacts"],
                        force_deviation=verlet["deviation"]["contact_force_over_max"],
                        sigma_yy_deviation=verlet["deviation"]["sigma_yy_relative"],
                        position_deviation=verlet["deviation"]["position_over_mean_overlap"]))
    return out


def write(path, rows):
    """The table (plain column names, a missing value as an empty field) and its sidecar."""
    names = list(rows[0])
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(names)
        for r in rows:
            w.writerow(["" if isinstance(r[k], float) and math.isnan(r[k]) else r[k] for k in names])
    with open(path[:-4] + "-columns.csv", "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["column", "unit", "description"])
        w.writerows([n, UNITS[n], ""] for n in names)


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: (v if k == "route" else cell(v)) for k, v in r.items()} for r in rows]


def mean_sem(v):
    v = [x for x in v if math.isfinite(x)]
    n = len(v)
    m = sum(v) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1)) if n > 1 else math.nan
    return m, sd / math.sqrt(n), n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", help="scripts/timestep-study's run directory")
    ap.add_argument("--table", default="docs/data/timestep-study.csv")
    a = ap.parse_args()
    compare_path = a.table.replace(".csv", "-compare.csv")
    if a.runs:
        write(a.table, read_runs(a.runs))
        compares = read_compares(a.runs)
        if compares:
            write(compare_path, compares)
    rows = read(a.table)
    deltas = sorted({r["delta"] for r in rows})

    if os.path.exists(compare_path):
        print("ARKODE reference, loaded packings (box porosity 0.07), 2 t_c of loading at mu = 0.3: Verlet's deviation")
        print("\n| delta | dt / t_c | contacts | contact force / largest | sigma_yy (relative) |\n|---|---|---|---|---|")
        for c in read(compare_path):
            print(f"| {c['delta']:g} | {c['step_fraction']:g} | {c['contacts']:.0f} | {c['force_deviation']:.2e} "
                  f"| {c['sigma_yy_deviation']:.1e} |")

    print(f"\nPaired: the same compacted packing cycled at dt = {PRODUCTION} t_c and at {PAPER} t_c; "
          "relative difference [%], mean +- standard error over the packings")
    print("\n| delta | packings | " + " | ".join(QUANTITIES) + " |\n" + "|---" * (len(QUANTITIES) + 2) + "|")
    for d in deltas:
        base = {r["seed"]: r for r in rows if r["route"] == "pair" and r["delta"] == d and r["step_fraction"] == PAPER}
        prod = {r["seed"]: r for r in rows if r["route"] == "pair" and r["delta"] == d and r["step_fraction"] == PRODUCTION}
        seeds = sorted(set(base) & set(prod))
        cells = []
        for q in QUANTITIES:
            m, e, _ = mean_sem([100 * (prod[s][q] / base[s][q] - 1) for s in seeds])
            cells.append(f"{m:+.2f} +- {e:.2f}")
        print(f"| {d:g} | {len(seeds)} | " + " | ".join(cells) + " |")

    print(f"\nEnsembles: every run at a dt (the whole protocol, and the paired cycles); mean at {PAPER} t_c, "
          f"and the relative difference of the mean at {PRODUCTION} t_c [%] +- its standard error")
    print("\n| delta | runs per dt | " + " | ".join(QUANTITIES) + " |\n" + "|---" * (len(QUANTITIES) + 2) + "|")
    for d in deltas:
        cells = []
        for q in QUANTITIES:
            m0, e0, n0 = mean_sem([r[q] for r in rows if r["delta"] == d and r["step_fraction"] == PAPER])
            m1, e1, n1 = mean_sem([r[q] for r in rows if r["delta"] == d and r["step_fraction"] == PRODUCTION])
            cells.append(f"{m0:.4g}: {100 * (m1 / m0 - 1):+.2f} +- {100 * math.hypot(e0, e1) / m0:.2f}")
        print(f"| {d:g} | {n0}, {n1} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()

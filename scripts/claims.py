#!/usr/bin/env python3
"""The numbers behind docs/REPRODUCTION.md's claims table, from a sweep's ensemble analysis.

    /usr/bin/python3 scripts/claims.py SWEEP_DIR/analysis

reads SWEEP_DIR/analysis/ensemble/*.csv (granular-analyze --sweep) and prints, claim by claim,
what was measured: trend slopes with their standard errors (over the runs), means with standard
errors per (delta, mu). No verdict is computed here: the slope and its error are printed and
the reader (docs/REPRODUCTION.md) says whether the claim holds.
"""
import csv
import math
import os
import sys


def read(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [h.split("[")[0] for h in rows[0]]
    return [dict(zip(names, map(float, r))) for r in rows[1:]]


def fmt(v, e=None, scale=1.0, digits=3):
    if v is None or not math.isfinite(v):
        return "n/a"
    s = f"{v * scale:.{digits}g}"
    if e is not None and math.isfinite(e):
        s += f" +- {e * scale:.2g}"
    return s


def main(d):
    ens = os.path.join(d, "ensemble")
    pts = read(os.path.join(ens, "points.csv"))
    deltas = sorted({p["delta"] for p in pts})
    mus = sorted({p["mu"] for p in pts})

    def at(delta, mu):
        for p in pts:
            if abs(p["delta"] - delta) < 1e-9 and abs(p["mu"] - mu) < 1e-9:
                return p
        return None

    def trend(kind, q):
        path = os.path.join(ens, kind, q + ".csv")
        return read(path) if os.path.exists(path) else []

    print(f"deltas {deltas}, mus {mus}, runs per point: " +
          ", ".join(f"({p['delta']:g},{p['mu']:g}):{p['runs']:.0f}" for p in pts))
    for q, scale, unit in [("K_peak", 1e-9, "GPa"), ("K_at_stress", 1e-9, "GPa"), ("K_peak_unloading", 1e-9, "GPa"),
                           ("Z", 1, ""), ("porosity", 1, ""), ("xi_av_over_Rav", 1, ""), ("long_a_n", 1, ""),
                           ("long_a_t", 1, ""), ("short_a_n", 1, ""), ("short_a_t", 1, ""), ("alpha", 1, "")]:
        print(f"\n{q} [{unit}] mean +- sem per delta (rows) and mu (columns)")
        for dl in deltas:
            cells = []
            for mu in mus:
                p = at(dl, mu)
                cells.append(fmt(p[q + "_mean"], p[q + "_sem"], scale) if p else "-")
            print(f"  delta {dl:4.2f}: " + " | ".join(f"{c:>18}" for c in cells))
        for t in trend("trend_delta", q):
            print(f"  d{q}/d delta at mu {t['mu']:g}: {fmt(t['slope'], t['slope_error'], scale)} {unit} per unit delta"
                  f" ({t['runs']:.0f} runs, {t['distinct_x']:.0f} deltas)")
        for t in trend("trend_mu", q):
            print(f"  d{q}/d mu at delta {t['delta']:g}: {fmt(t['slope'], t['slope_error'], scale)} {unit} per unit mu"
                  f" ({t['runs']:.0f} runs)")
    print("\nporosity: delta of the largest mean porosity per mu")
    for mu in mus:
        rows = [at(dl, mu) for dl in deltas if at(dl, mu)]
        best = max(rows, key=lambda p: p["porosity_mean"])
        print(f"  mu {mu:g}: delta {best['delta']:g} (porosity {best['porosity_mean']:.4f})")
    print("\np_n, p_t (free p) per delta >= 0.2, mean over mu (mean of the point means)")
    for cls in ["all", "long", "short"]:
        for q in ["p_n", "p_t"]:
            vals = [p[f"{cls}_{q}_mean"] for p in pts if p["delta"] >= 0.2 - 1e-9 and math.isfinite(p[f"{cls}_{q}_mean"])]
            if vals:
                m = sum(vals) / len(vals)
                sd = math.sqrt(sum((v - m) ** 2 for v in vals) / max(1, len(vals) - 1))
                print(f"  {cls} {q}: {m:.3f} (scatter over points {sd:.3f}, {len(vals)} points)")
    print("\nFig. 3: per-contact slope c1 of Fn/<Fn> = c0 + c1 l/2Rav, and the mean Fn of long / short contacts")
    for dl in deltas:
        cells = []
        for mu in mus:
            p = at(dl, mu)
            if p:
                cells.append(f"mu {mu:g}: c1 {fmt(p['fn_length_slope_mean'], p['fn_length_slope_sem'])}, "
                             f"<Fn>long {fmt(p['mean_fn_long_mean'])}, <Fn>short {fmt(p['mean_fn_short_mean'])}")
        print(f"  delta {dl:4.2f}: " + "; ".join(cells))
    print("\nshort-contact network: fraction of runs spanning y, largest cluster / short network")
    for dl in deltas:
        cells = []
        for mu in mus:
            p = at(dl, mu)
            if p:
                cells.append(f"mu {mu:g}: spans {fmt(p['short_spans_y_mean'])}, largest {fmt(p['short_largest_fraction_network_mean'], p['short_largest_fraction_network_sem'])}")
        print(f"  delta {dl:4.2f}: " + "; ".join(cells))
    print("\nlimit cycle: mean cycles per point")
    for dl in deltas:
        print(f"  delta {dl:4.2f}: " + ", ".join(
            f"mu {mu:g}: {fmt(at(dl, mu)['cycles_mean'])} (limit {fmt(at(dl, mu)['limit_cycle_mean'])})" for mu in mus if at(dl, mu)))


if __name__ == "__main__":
    main(sys.argv[1])

#!/usr/bin/env python3
"""Figures of a sweep's ensemble analysis (granular-analyze --sweep DIR; docs/ANALYSIS.md, "Sweeps").

    python3 plot_sweep.py DIR/analysis

reads the CSV tables under DIR/analysis/ensemble/ and writes DIR/analysis/figures/*.png, the
equivalents of the paper's figures with error bars (standard errors of the mean over the
packings of each (delta, mu); single runs have none):
  fig1_bulk_modulus.png        K (Eq. 1) against delta per mu: at the limit-cycle peak (loading
                               tangent) and at a fixed stress level
  fig2_coordination_porosity.png  Z and porosity at the peak against delta per mu
  fig3_fn_by_length.png        <Fn>_l/<Fn> against l/2Rav, delta = 0, 30, 50, 70 % (mu = 0.3)
  fig5_interpenetration.png    xi_av/Rav against delta per mu
  fig7_fn_orientation.png      <Fn>_phi/<Fn>, long and short contacts, delta = 30, 50, 70 % (mu = 0.3)
  fig8_ft_orientation.png      <Ft>_phi/<Fn>, the same
  fig9_anisotropy.png          a_n and a_t (Eqs. 2-3) of long and short contacts against delta per mu
  convergence.png              loop distance against cycle per delta (mu = 0.3)
Exit 3 when matplotlib or numpy is missing (granular-analyze reports it), 1 on other errors.
"""
import csv
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:
    print(f"plot_sweep.py: {e}", file=sys.stderr)
    sys.exit(3)

GPA = 1e-9


def read(path):
    """A CSV table as {column name (without [unit]): numpy array}."""
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [h.split("[")[0] for h in rows[0]]
    cols = {n: [] for n in names}
    for r in rows[1:]:
        for n, v in zip(names, r):
            cols[n].append(float(v))
    return {n: np.array(v) for n, v in cols.items()}


def nearest(values, target, tol=0.026):
    """The value of `values` nearest `target` if within tol, else None."""
    if len(values) == 0:
        return None
    v = min(values, key=lambda x: abs(x - target))
    return v if abs(v - target) <= tol else None


def errorbar(ax, x, y, e, **kw):
    e = np.where(np.isfinite(e), e, 0.0)
    ax.errorbar(x, y, yerr=e, capsize=3, marker="o", ms=4, **kw)


def by_mu(points, runs, ax, q, scale=1.0, label_runs=True):
    mus = sorted(set(points["mu"]))
    for k, mu in enumerate(mus):
        m = points["mu"] == mu
        order = np.argsort(points["delta"][m])
        x = 100 * points["delta"][m][order]
        errorbar(ax, x, scale * points[q + "_mean"][m][order], scale * points[q + "_sem"][m][order],
                 color=f"C{k}", label=f"mu = {mu:g}")
        if runs is not None:
            r = runs["mu"] == mu
            ax.plot(100 * runs["delta"][r], scale * runs[q][r], ".", color=f"C{k}", alpha=0.35, ms=4)
    ax.set_xlabel("polydispersity delta [%]")
    ax.legend(fontsize=8)


def main(d):
    ens = os.path.join(d, "ensemble")
    figs = os.path.join(d, "figures")
    os.makedirs(figs, exist_ok=True)
    points = read(os.path.join(ens, "points.csv"))
    runs = read(os.path.join(ens, "runs.csv"))
    n_runs = len(runs["run"])
    note = f"{n_runs} runs; bars: standard error over packings; dots: single runs"

    # Fig. 1
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    by_mu(points, runs, axes[0], "K_peak", GPA)
    axes[0].set_ylabel("K at the limit-cycle peak [GPa]")
    axes[0].set_title("Eq. (1), loading tangent at eps_yy^max", fontsize=9)
    by_mu(points, runs, axes[1], "K_at_stress", GPA)
    axes[1].set_ylabel("K at fixed sigma_yy [GPa]")
    axes[1].set_title("Eq. (1) on the loading branch at a fixed stress level", fontsize=9)
    fig.suptitle("Fig. 1: bulk modulus against polydispersity (" + note + ")", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "fig1_bulk_modulus.png"), dpi=110)
    plt.close(fig)

    # Fig. 2
    fig, axes = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    by_mu(points, runs, axes[0], "Z")
    axes[0].set_ylabel("mean coordination Z")
    by_mu(points, runs, axes[1], "porosity")
    axes[1].set_ylabel("porosity at the peak")
    fig.suptitle("Fig. 2: coordination and porosity (" + note + ")", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "fig2_coordination_porosity.png"), dpi=110)
    plt.close(fig)

    # Fig. 5
    fig, ax = plt.subplots(figsize=(6, 4))
    by_mu(points, runs, ax, "xi_av_over_Rav")
    ax.set_ylabel("mean interpenetration xi_av / Rav")
    ax.set_title("Fig. 5 (" + note + ")", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "fig5_interpenetration.png"), dpi=110)
    plt.close(fig)

    # Fig. 9
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, q, lab in [(axes[0, 0], "long_a_n", "a_n, long contacts"), (axes[0, 1], "short_a_n", "a_n, short contacts"),
                       (axes[1, 0], "long_a_t", "a_t, long contacts"), (axes[1, 1], "short_a_t", "a_t, short contacts")]:
        by_mu(points, runs, ax, q)
        ax.set_ylabel(lab)
    fig.suptitle("Fig. 9: anisotropies of Eqs. (2)-(3), free p (" + note + ")", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "fig9_anisotropy.png"), dpi=110)
    plt.close(fig)

    mus = sorted(set(points["mu"]))
    mu_ref = nearest(mus, 0.3, tol=1.0)

    # Fig. 3
    t = read(os.path.join(ens, "fn_by_length.csv"))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    deltas = sorted(set(t["delta"][t["mu"] == mu_ref])) if len(t["delta"]) else []
    for k, target in enumerate([0.0, 0.3, 0.5, 0.7]):
        dv = nearest(deltas, target)
        if dv is None:
            continue
        m = (t["delta"] == dv) & (t["mu"] == mu_ref) & (t["contacts"] >= 5)
        errorbar(ax, t["l_over_2rav"][m], t["fn_over_mean"][m], t["fn_over_mean_sem"][m], color=f"C{k}",
                 label=f"delta = {100 * dv:g} %")
    ax.axhline(1, ls="--", color="grey", lw=0.8)
    ax.axvline(1, ls="--", color="grey", lw=0.8)
    ax.set_xlabel("l / 2Rav")
    ax.set_ylabel("<Fn>_l / <Fn>")
    ax.set_title(f"Fig. 3, mu = {mu_ref:g}: bins with >= 5 contacts", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "fig3_fn_by_length.png"), dpi=110)
    plt.close(fig)

    # Figs. 7-8
    o = read(os.path.join(ens, "orientation.csv"))
    for name, col, lab in [("fig7_fn_orientation.png", "fn_over_mean", "<Fn>_phi / <Fn>"),
                           ("fig8_ft_orientation.png", "ft_over_mean", "<Ft>_phi / <Fn>")]:
        fig, axes = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
        deltas = sorted(set(o["delta"][o["mu"] == mu_ref])) if len(o["delta"]) else []
        for row, (cls, title) in enumerate([(1, "long contacts, l > 2Rav"), (2, "short contacts, l <= 2Rav")]):
            ax = axes[row]
            for k, target in enumerate([0.3, 0.5, 0.7]):
                dv = nearest(deltas, target)
                if dv is None:
                    continue
                m = (o["delta"] == dv) & (o["mu"] == mu_ref) & (o["class"] == cls) & (o["contacts"] > 0)
                errorbar(ax, o["phi_deg"][m], o[col][m], o[col + "_sem"][m], color=f"C{k}",
                         label=f"delta = {100 * dv:g} %")
            ax.set_ylabel(lab)
            ax.set_title(title + f", mu = {mu_ref:g}", fontsize=9)
            ax.legend(fontsize=8)
        axes[1].set_xlabel("phi [deg] from the y (loading) axis")
        fig.suptitle(("Fig. 7" if "fn" in col else "Fig. 8") + ": orientation at the limit-cycle peak", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(figs, name), dpi=110)
        plt.close(fig)

    # Convergence of the loops.
    c = read(os.path.join(ens, "convergence.csv"))
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, dv in enumerate(sorted(set(c["delta"][c["mu"] == mu_ref])) if len(c["delta"]) else []):
        m = (c["delta"] == dv) & (c["mu"] == mu_ref) & np.isfinite(c["loop_distance_mean"])
        ax.semilogy(c["cycle"][m], c["loop_distance_mean"][m], marker="o", ms=3, color=f"C{k % 10}",
                    label=f"delta = {100 * dv:g} %")
    ax.set_xlabel("cycle")
    ax.set_ylabel("loop distance to the previous cycle (mean)")
    ax.set_title(f"convergence of the hysteresis loops, mu = {mu_ref:g}", fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "convergence.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: plot_sweep.py DIR/analysis", file=sys.stderr)
        sys.exit(2)
    try:
        main(sys.argv[1])
    except Exception as e:  # noqa: BLE001 - any failure: the data are written, say why
        print(f"plot_sweep.py: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(1)

#!/usr/bin/env python3
"""Figures of a granular-analyze output directory (docs/ANALYSIS.md).

    python3 plot.py DIR

reads DIR/results.h5 and DIR/summary.json and writes DIR/figures/*.png:
  loops.png        stress-strain loops of every cycle (sigma_yy and sigma_xx against eps_yy), the
                   loading branch solid, the unloading branch dashed
  modulus.png      K against sigma_yy (log-log) on both branches, with the power-law fit
  convergence.png  per-cycle loop distance (with the tolerance), loop area and peak stress
plus the Section IV figures of plot_network.py when it sits beside this file.
Exit 3 when matplotlib, numpy or h5py is missing (granular-analyze reports it), 1 on other errors.
"""
import json
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    import h5py
    from matplotlib.lines import Line2D
    from matplotlib.ticker import MaxNLocator
except ImportError as e:  # granular-analyze turns exit 3 into a plain message
    print(f"plot.py: {e}", file=sys.stderr)
    sys.exit(3)

GPA = 1e-9


def table(f, name):
    """One results.h5 table as {column: numpy array}."""
    g = f[name]
    return {k: g[k][()] for k in g.attrs["columns"].split(",")}


def scalar(summary, section, name):
    s = summary["sections"].get(section, {}).get(name)
    if s is None or s["value"] is None:
        return float("nan"), None
    return s["value"], s["error"]


def cycle_colours(cycles):
    cmap = plt.get_cmap("viridis")
    lo, hi = min(cycles), max(cycles)
    norm = matplotlib.colors.Normalize(vmin=lo, vmax=hi) if hi > lo else matplotlib.colors.Normalize(lo - 0.5, lo + 0.5)
    return cmap, norm


def integer_ticks(axis):
    """Cycle numbers: integer ticks only (one tick is enough, e.g. a run of a single cycle)."""
    axis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))


def title_of(summary):
    delta, _ = scalar(summary, "run", "polydispersity")
    mu, _ = scalar(summary, "run", "friction")
    n, _ = scalar(summary, "run", "grains")
    return f"N = {int(n)}, $\\delta$ = {delta:g}, $\\mu$ = {mu:g}"


def plot_loops(f, summary, out):
    t = table(f, "hysteresis/loops")
    cycles = sorted(set(int(c) for c in t["cycle"]))
    cmap, norm = cycle_colours(cycles)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharex=True, constrained_layout=True)
    # Each branch drawn on its own (phase 1 loading, 2 unloading), told apart by the line style:
    # which one lies above depends on the stress component, the cycle and the strain.
    phases = ((1, "-", "loading"), (2, "--", "unloading")) if "phase" in t else ((None, "-", None),)
    for c in cycles:
        for phase, style, _ in phases:
            m = (t["cycle"] == c) if phase is None else (t["cycle"] == c) & (t["phase"] == phase)
            for ax, key in zip(axes, ("sigma_yy", "sigma_xx")):
                ax.plot(t["eps_yy"][m], t[key][m] * GPA, color=cmap(norm(c)), lw=1.2, ls=style)
    axes[0].set_ylabel(r"$\sigma_{yy}$ [GPa]")
    axes[1].set_ylabel(r"$\sigma_{xx}$ [GPa]")
    for ax in axes:
        ax.set_xlabel(r"$\epsilon_{yy}$ [1]")
        ax.grid(alpha=0.3)
        if phases[0][0] is not None:
            ax.legend(handles=[Line2D([], [], color="0.25", lw=1.2, ls=style, label=f"{name} branch")
                               for _, style, name in phases], loc="upper left", fontsize=9)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=axes, shrink=0.9)
    cb.set_label("cycle")
    integer_ticks(cb.ax.yaxis)
    fig.suptitle(f"Stress-strain loops of all cycles ({title_of(summary)})")
    fig.savefig(os.path.join(out, "loops.png"), dpi=130)
    plt.close(fig)


def plot_modulus(f, summary, out):
    t = table(f, "modulus/curves")
    fit = table(f, "modulus/fit")
    chosen = int(scalar(summary, "modulus", "cycle")[0])
    fig, ax = plt.subplots(figsize=(7.2, 5.2), constrained_layout=True)
    others = (t["cycle"] != chosen) & (t["branch"] == 1) & (t["K"] > 0) & (t["sigma_yy"] > 0)
    if others.any():
        ax.loglog(t["sigma_yy"][others] * GPA, t["K"][others] * GPA, ".", color="0.75", ms=3,
                  label="K, Eq. (1), loading, other cycles")
    for branch, colour, label in ((1, "C0", "loading"), (2, "C1", "unloading")):
        m = (t["cycle"] == chosen) & (t["branch"] == branch) & (t["K"] > 0) & (t["sigma_yy"] > 0)
        ax.loglog(t["sigma_yy"][m] * GPA, t["K"][m] * GPA, "o", ms=3.5, color=colour,
                  label=f"K, Eq. (1), {label}, cycle {chosen}")
        m2 = m & (t["K_2d"] > 0)
        ax.loglog(t["sigma_yy"][m2] * GPA, t["K_2d"][m2] * GPA, "x", ms=3.5, color=colour, alpha=0.5,
                  label=f"true 2D K, {label}, cycle {chosen}")
    alpha, alpha_err = scalar(summary, "modulus", "alpha")
    k0, _ = scalar(summary, "modulus", "K0")
    if len(fit["sigma_yy"]):
        err = f" $\\pm$ {alpha_err:.2g}" if alpha_err is not None else ""
        ax.loglog(fit["sigma_yy"] * GPA, fit["K_fit"] * GPA, "k-", lw=2,
                  label=f"fit $K = K_0\\sigma_{{yy}}^\\alpha$: $\\alpha$ = {alpha:.3f}{err}, "
                        f"$K_0$ = {k0:.3g} Pa$^{{1-\\alpha}}$")
        lo, _ = scalar(summary, "modulus", "fit_sigma_min")
        hi, _ = scalar(summary, "modulus", "fit_sigma_max")
        ax.axvspan(lo * GPA, hi * GPA, color="k", alpha=0.05, label="fit window")
    kp, kp_err = scalar(summary, "modulus", "K_peak")
    sp, _ = scalar(summary, "modulus", "sigma_yy_peak")
    if kp > 0:
        ax.loglog([sp * GPA], [kp * GPA], "r*", ms=14, label=f"K at the peak (tangent) = {kp * GPA:.1f} GPa")
    ax.set_xlabel(r"$\sigma_{yy}$ [GPa]")
    ax.set_ylabel("bulk modulus [GPa]")
    ax.set_title(f"Bulk modulus against vertical stress ({title_of(summary)})")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7.5, loc="lower right")
    fig.savefig(os.path.join(out, "modulus.png"), dpi=130)
    plt.close(fig)


def plot_convergence(f, summary, out):
    t = table(f, "hysteresis/cycles")
    tol, _ = scalar(summary, "hysteresis", "tolerance")
    limit, _ = scalar(summary, "hysteresis", "limit_cycle")
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    c = t["cycle"]
    d = t["loop_distance"]
    ok = np.isfinite(d) & (d > 0)
    axes[0].semilogy(c[ok], d[ok], "o-", label="loop distance")
    axes[0].axhline(tol, color="r", ls="--", label=f"tolerance {tol:g}")
    if np.isfinite(limit):
        axes[0].axvline(limit, color="g", ls=":", label=f"limit cycle reached: {int(limit)}")
    axes[0].set_ylabel(r"RMS $\Delta\sigma_{yy}$ / max $|\sigma_{yy}|$ [1]")
    axes[0].set_title("Distance to the previous loop")
    axes[0].legend(fontsize=8)
    axes[1].plot(c, t["loop_area"] * 1e-6, "o-")
    axes[1].set_ylabel(r"loop area $\oint\sigma_{yy}\,d\epsilon_{yy}$ [MJ/m$^3$]")
    axes[1].set_title("Energy dissipated per cycle")
    axes[2].plot(c, t["sigma_yy_peak"] * GPA, "o-", label=r"peak $\sigma_{yy}$")
    axes[2].plot(c, t["sigma_xx_at_peak"] * GPA, "s-", label=r"$\sigma_{xx}$ at the peak")
    axes[2].set_ylabel("stress [GPa]")
    axes[2].set_title("Stress at maximum compression")
    axes[2].legend(fontsize=8)
    for ax in axes:
        ax.set_xlabel("cycle")
        ax.set_xlim(c.min() - 0.5, c.max() + 0.5)
        ax.grid(alpha=0.3, which="both")
        integer_ticks(ax.xaxis)
    fig.suptitle(f"Convergence to the limit cycle ({title_of(summary)})")
    fig.savefig(os.path.join(out, "convergence.png"), dpi=130)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 1
    d = argv[1]
    out = os.path.join(d, "figures")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(d, "summary.json")) as s:
        summary = json.load(s)
    with h5py.File(os.path.join(d, "results.h5"), "r") as f:
        plot_loops(f, summary, out)
        plot_modulus(f, summary, out)
        plot_convergence(f, summary, out)
        # Section IV: the network units' figures, when their script is installed beside this one.
        here = os.path.dirname(os.path.abspath(__file__))
        if os.path.exists(os.path.join(here, "plot_network.py")):
            sys.path.insert(0, here)
            import plot_network

            plot_network.plot_all(f, summary, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

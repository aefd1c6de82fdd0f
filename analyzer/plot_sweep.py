#!/usr/bin/env python3
"""Figures of a sweep's ensemble analysis (granular-analyze --sweep DIR; docs/ANALYSIS.md, "Sweeps").

    python3 plot_sweep.py DIR/analysis          (or DIR/analysis/results.h5)

reads the ensemble tables of DIR/analysis/results.h5 (the CSV tables under DIR/analysis/ensemble/
when there is no results.h5) and writes DIR/analysis/figures/*.png. Every figure shows exactly the
delta and mu values present in the table it draws; nothing of the paper's design is assumed.
Error bars are standard errors of the mean over the packings of a (delta, mu); a point or bin with
a single run has none (the legend says 'single run').

  fig1_bulk_modulus.png           K (Eq. 1) against delta, one line per mu: at the limit-cycle peak
                                  (loading tangent) and at a fixed stress level
  fig2_coordination_porosity.png  Z and porosity at the peak against delta per mu
  fig5_interpenetration.png       xi_av/Rav against delta per mu
  fig9_anisotropy.png             a_n and a_t (Eqs. 2-3) of long and short contacts against delta per mu
    (these four: against mu, one line per delta, when the sweep has a single delta and several mu)
  fig3_fn_by_length.png           <Fn>_l/<Fn> against l/2Rav, one line per delta, one panel per mu
  fig7_fn_orientation.png         <Fn>_phi/<Fn>: rows long / short contacts, one panel per mu,
                                  one line per delta
  fig8_ft_orientation.png         <Ft>_phi/<Fn>, the same
  convergence.png                 mean loop distance against cycle, one line per delta, one panel per mu

Runs that did not become stationary are marked (x) where the tables say so: a column `stationary`
(1/0) of ensemble/runs, or `runs_stationary` of ensemble/points. A figure whose table is missing or
empty is not written; the reason is printed on stderr (exit status 0: the other figures are drawn).
Exit 3 when matplotlib or numpy is missing (granular-analyze reports it), 2 on bad usage, 1 on
other errors.
"""
import csv
import os
import sys
import textwrap

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D
    from matplotlib.ticker import MaxNLocator
except ImportError as e:
    print(f"plot_sweep.py: {e}", file=sys.stderr)
    sys.exit(3)
try:
    import h5py
except ImportError:  # the CSV tables are read instead
    h5py = None

GPA = 1e-9
DPI = 110
# The file names are linked from the docs (docs/ANALYSIS.md, docs/REPRODUCTION.md): keep them.
FIG1 = "fig1_bulk_modulus.png"
FIG2 = "fig2_coordination_porosity.png"
FIG3 = "fig3_fn_by_length.png"
FIG5 = "fig5_interpenetration.png"
FIG7 = "fig7_fn_orientation.png"
FIG8 = "fig8_ft_orientation.png"
FIG9 = "fig9_anisotropy.png"
CONVERGENCE = "convergence.png"
FIGURES = (FIG1, FIG2, FIG3, FIG5, FIG7, FIG8, FIG9, CONVERGENCE)
MIN_BIN_CONTACTS = 5   # Fig. 3: bins with fewer contacts are left out (unless a line has no other)


class Skip(Exception):
    """A figure that cannot be drawn from the tables; the message says why."""


# ----------------------------------------------------------------------------------------------
# Reading

def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def read_h5(path):
    """Every table of results.h5 (a group with a `columns` attribute) as {name: {column: array}}."""
    tables = {}
    scalars = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if not isinstance(obj, h5py.Group):
                return
            if "columns" in obj.attrs:
                names = [c for c in _text(obj.attrs["columns"]).split(",") if c]
                tables[name] = {c: np.asarray(obj[c][()], dtype=float) for c in names if c in obj}
            elif name.startswith("scalars/") and name.count("/") == 1:
                scalars[name[len("scalars/"):]] = {k: v for k, v in obj.attrs.items()}

        f.visititems(visit)
    return tables, scalars


def _cell(v):
    """A CSV cell as a number: an empty field is a missing value (NaN)."""
    return float(v) if v.strip() else float("nan")


def read_csv_dir(d):
    """The CSV tables under d/ensemble: plain column names, a missing value as an empty field;
    the units are in the sidecars NAME-columns.csv, which are not tables (analyses written
    before the sidecars had name[unit] header cells, read too)."""
    tables = {}
    root = os.path.join(d, "ensemble")
    for base, _, files in os.walk(root):
        for fn in files:
            if not fn.endswith(".csv") or fn.endswith("-columns.csv"):
                continue
            path = os.path.join(base, fn)
            with open(path) as f:
                rows = list(csv.reader(f))
            if not rows:
                continue
            names = [h.split("[")[0] for h in rows[0]]
            cols = [[_cell(r[k]) for r in rows[1:]] for k in range(len(names))]
            name = os.path.relpath(path, d)[:-4].replace(os.sep, "/")
            tables[name] = {n: np.asarray(c, dtype=float) for n, c in zip(names, cols)}
    return tables


def key(v):
    """(delta, mu) values rounded as the analyzer groups them (1e-9)."""
    return np.round(np.asarray(v, dtype=float), 9)


def present(t, col):
    """The distinct finite values of a column, sorted."""
    v = key(t[col])
    return sorted(set(float(x) for x in v[np.isfinite(v)]))


class Ensemble:
    """The ensemble tables of one sweep analysis, with the lookups the figures need."""

    def __init__(self, tables, scalars=None, source=""):
        self.tables = tables
        self.scalars = scalars or {}
        self.source = source

    @classmethod
    def load(cls, path):
        """path: DIR (results.h5 inside it, else DIR/ensemble/*.csv) or a results.h5 file."""
        if os.path.isdir(path):
            h5 = os.path.join(path, "results.h5")
            if os.path.exists(h5) and h5py is not None:
                return cls(*read_h5(h5), source=h5)
            if os.path.isdir(os.path.join(path, "ensemble")):
                return cls(read_csv_dir(path), source=os.path.join(path, "ensemble"))
            raise FileNotFoundError(f"{path}: neither results.h5 (with h5py) nor ensemble/*.csv")
        if h5py is None:
            raise RuntimeError(f"{path}: reading results.h5 needs h5py (Debian: python3-h5py)")
        return cls(*read_h5(path), source=path)

    def table(self, name, columns):
        """The table, or Skip with the reason (absent, a column missing, no rows)."""
        t = self.tables.get(name)
        if t is None:
            raise Skip(f"no table {name} in {self.source}")
        missing = [c for c in columns if c not in t]
        if missing:
            raise Skip(f"table {name} lacks column(s) {', '.join(missing)}")
        if len(t[columns[0]]) == 0:
            raise Skip(f"table {name} has no rows")
        return t

    def optional(self, name, columns=()):
        t = self.tables.get(name)
        if t is None or any(c not in t for c in columns):
            return None
        return t

    def scalar(self, section, name):
        try:
            return float(self.scalars[section][name])
        except (KeyError, TypeError, ValueError):
            return float("nan")

    def runs_at(self, delta, mu):
        """Number of runs of a (delta, mu) from ensemble/points, or None."""
        p = self.optional("ensemble/points", ("delta", "mu", "runs"))
        if p is None:
            return None
        m = (key(p["delta"]) == delta) & (key(p["mu"]) == mu)
        return int(p["runs"][m][0]) if m.any() and np.isfinite(p["runs"][m][0]) else None

    def not_stationary(self, delta, mu):
        """(runs not stationary, runs) of a (delta, mu), or None where no table records it."""
        r = self.optional("ensemble/runs", ("delta", "mu", "stationary"))
        if r is not None:
            m = (key(r["delta"]) == delta) & (key(r["mu"]) == mu) & np.isfinite(r["stationary"])
            if m.any():
                return int(np.sum(r["stationary"][m] == 0)), int(m.sum())
        p = self.optional("ensemble/points", ("delta", "mu", "runs", "runs_stationary"))
        if p is not None:
            m = (key(p["delta"]) == delta) & (key(p["mu"]) == mu)
            if m.any() and np.isfinite(p["runs_stationary"][m][0]) and np.isfinite(p["runs"][m][0]):
                n = int(p["runs"][m][0])
                return n - int(p["runs_stationary"][m][0]), n
        return None

    def stationarity_known(self):
        return (self.optional("ensemble/runs", ("stationary",)) is not None
                or self.optional("ensemble/points", ("runs_stationary",)) is not None)


# ----------------------------------------------------------------------------------------------
# Labels (the mathtext of plot.py's per-run figures)

def num(v):
    return f"{v:.4g}"


def delta_label(d):
    return rf"$\delta$ = {num(100 * d)} %"


def mu_label(m):
    return rf"$\mu$ = {num(m)}"


def runs_note(counts):
    """'single run', '3 runs' or '2-3 runs' for the run counts of a line."""
    c = sorted(set(int(n) for n in counts if np.isfinite(n) and n > 0))
    if not c:
        return None
    if c == [1]:
        return "single run"
    if len(c) == 1:
        return f"{c[0]} runs"
    return f"{c[0]}-{c[-1]} runs"


def stationary_note(ns):
    """', 1 of 3 runs not stationary' or '' (none, or not recorded)."""
    if ns is None or ns[0] == 0:
        return ""
    return f", {ns[0]} of {ns[1]} run{'s' if ns[1] != 1 else ''} not stationary"


def colours(n):
    if n <= 10:
        return [f"C{k}" for k in range(n)]
    cmap = plt.get_cmap("viridis")
    return [cmap(k / (n - 1)) for k in range(n)]


def sem_bars(e, n):
    """Error bars only where the standard error is defined (two runs or more, finite)."""
    return np.isfinite(e) & (n >= 2)


def legend(ax, extra=(), **kw):
    handles, labels = ax.get_legend_handles_labels()
    handles += [h for h in extra]
    if handles:
        ax.legend(handles=handles, **{"fontsize": 7.5, **kw})


def no_data(ax, text):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=9, color="0.4",
            wrap=True)


def suptitle(fig, text):
    """The figure's title, wrapped to the figure's width (a one-panel figure is narrow)."""
    width = max(40, int(13 * fig.get_figwidth()))
    fig.suptitle("\n".join(textwrap.fill(part, width) for part in text.split("\n")), fontsize=9)


def say(name, text):
    print(f"plot_sweep.py: {name}: {text}", file=sys.stderr)


# ----------------------------------------------------------------------------------------------
# Figs. 1, 2, 5, 9: ensemble means of one quantity per (delta, mu)

class Design:
    """Which axis the per-point figures use: delta on x, one line per mu (unless the sweep has a
    single delta and several mu: then mu on x, one line per delta)."""

    def __init__(self, points):
        self.deltas = present(points, "delta")
        self.mus = present(points, "mu")
        self.x, self.s = ("mu", "delta") if len(self.deltas) == 1 and len(self.mus) > 1 else ("delta", "mu")
        self.series = self.mus if self.s == "mu" else self.deltas

    def xv(self, v):
        return 100 * np.asarray(v) if self.x == "delta" else np.asarray(v)

    def xlabel(self):
        return r"polydispersity $\delta$ [%]" if self.x == "delta" else r"micro friction $\mu$ [1]"

    def series_label(self, s):
        return mu_label(s) if self.s == "mu" else delta_label(s)


def quantity_panel(ax, ens, design, q, scale, ylabel, name):
    """One quantity's means against the design's x axis, one line per series value, error bars
    where defined, the single runs as dots, runs not stationary as x. Returns the (delta, mu)
    pairs drawn."""
    p = ens.tables["ensemble/points"]
    if ax.get_subplotspec().is_last_row():
        ax.set_xlabel(design.xlabel())
    ax.set_ylabel(ylabel)
    if q + "_mean" not in p:
        no_data(ax, f"no column {q}_mean in ensemble/points")
        say(name, f"no column {q}_mean in ensemble/points: its panel is empty")
        return set()
    runs = ens.optional("ensemble/runs", ("delta", "mu", q))
    flags = runs is not None and "stationary" in runs
    cs = colours(len(design.series))
    n_all = p["runs"] if "runs" in p else np.full(len(p["delta"]), np.nan)
    sem_all = p[q + "_sem"] if q + "_sem" in p else np.full(len(p["delta"]), np.nan)
    drawn = set()
    extra = {}
    for k, s in enumerate(design.series):
        m = (key(p[design.s]) == s) & np.isfinite(p[q + "_mean"])
        undefined = (key(p[design.s]) == s) & ~np.isfinite(p[q + "_mean"])
        for i in np.flatnonzero(undefined):
            say(name, f"{q} undefined at delta = {num(p['delta'][i])}, mu = {num(p['mu'][i])}: not drawn")
            where = f"{delta_label(p['delta'][i])}, {mu_label(p['mu'][i])}"
            extra["undefined" + where] = Line2D([], [], ls="", label=f"not defined at {where}")
        if not m.any():
            continue
        order = np.argsort(p[design.x][m])
        xs = design.xv(p[design.x][m][order])
        y = scale * p[q + "_mean"][m][order]
        e = scale * sem_all[m][order]
        n = n_all[m][order]
        d_m = list(zip(key(p["delta"][m][order]), key(p["mu"][m][order])))
        drawn.update((float(a), float(b)) for a, b in d_m)
        col = cs[k]
        label = design.series_label(s)
        note = runs_note(n)
        if note:
            label += f" ({note} per point)"
        ns = [ens.not_stationary(a, b) for a, b in d_m]
        if any(v is not None for v in ns):
            bad = sum(v[0] for v in ns if v is not None)
            tot = sum(v[1] for v in ns if v is not None)
            if bad:
                label += f"; {bad} of {tot} runs not stationary"
        ax.plot(xs, y, "-", color=col, lw=1.3, label=label, marker="o", ms=4.5,
                mfc=col if (n >= 2).all() else "white", mec=col)
        bars = sem_bars(e, n)
        if bars.any():
            ax.errorbar(xs[bars], y[bars], yerr=e[bars], fmt="o", ms=4.5, color=col, capsize=3, lw=1)
        single = ~(n >= 2)
        if single.any() and (n >= 2).any():
            ax.plot(xs[single], y[single], "o", ms=4.5, mfc="white", mec=col)
            extra["single"] = Line2D([], [], ls="", marker="o", mfc="white", mec="0.3",
                                     label="open: single run (no error bar)")
        # The single runs of points with several runs; x: runs that did not become stationary.
        if runs is not None:
            r = (key(runs[design.s]) == s) & np.isfinite(runs[q])
            xr, yr = design.xv(runs[design.x][r]), scale * runs[q][r]
            several = np.array([(ens.runs_at(a, b) or 1) >= 2
                                for a, b in zip(key(runs["delta"][r]), key(runs["mu"][r]))], dtype=bool)
            if several.any():
                ax.plot(xr[several], yr[several], ".", color=col, alpha=0.4, ms=4)
                extra["dots"] = Line2D([], [], ls="", marker=".", color="0.3", alpha=0.6, label="dots: single runs")
            if flags:
                bad = r.copy()
                bad[r] = runs["stationary"][r] == 0
                if bad.any():
                    ax.plot(design.xv(runs[design.x][bad]), scale * runs[q][bad], "x", color=col, ms=7, mew=1.5)
                    extra["x"] = Line2D([], [], ls="", marker="x", color="0.3", mew=1.5, label="x: run not stationary")
        if not flags and any(v is not None and v[0] > 0 for v in ns):
            # Only ensemble/points counts them (runs_stationary): the point is marked, not the run.
            bad = np.array([v is not None and v[0] > 0 for v in ns], dtype=bool)
            ax.plot(xs[bad], y[bad], "s", ms=11, mfc="none", mec=col, mew=1.2)
            extra["x"] = Line2D([], [], ls="", marker="s", mfc="none", mec="0.3",
                                label="square: point with runs not stationary")
    xv = design.xv(design.deltas if design.x == "delta" else design.mus).tolist()
    if len(xv) <= 12:   # ticks at the values of the design
        ax.set_xticks(xv)
        ax.set_xticklabels([num(v) for v in xv])
    if not drawn:
        no_data(ax, f"no finite {q} in ensemble/points")
        say(name, f"no finite {q} in ensemble/points: its panel is empty")
        return drawn
    ax.grid(alpha=0.3)
    legend(ax, extra.values())
    return drawn


def note_of(ens):
    """The figures' common note: runs, points, what the bars and marks are."""
    p = ens.tables["ensemble/points"]
    n_points = len(p["delta"])
    n_runs = int(np.nansum(p["runs"])) if "runs" in p else None
    parts = []
    if n_runs is not None:
        parts.append(f"{n_runs} run{'s' if n_runs != 1 else ''} in {n_points} ($\\delta$, $\\mu$) point"
                     f"{'s' if n_points != 1 else ''}")
    if "runs" in p and (p["runs"] >= 2).any():
        parts.append("bars: standard error of the mean over the packings")
    else:
        parts.append("one run per point: no error bars")
    if ens.stationarity_known():
        ns = [ens.not_stationary(a, b) for a, b in zip(key(p["delta"]), key(p["mu"]))]
        bad = sum(v[0] for v in ns if v is not None)
        parts.append(f"{bad} run{'s' if bad != 1 else ''} not stationary" if bad else "every run stationary")
    return "; ".join(parts)


def quantity_figure(ens, name, title, panels, shape, figsize, sharex=False):
    """A figure of per-point quantities; panels = [(q, scale, ylabel, panel title or None)]."""
    ens.table("ensemble/points", ("delta", "mu"))
    design = Design(ens.tables["ensemble/points"])
    fig, axes = plt.subplots(*shape, figsize=figsize, sharex=sharex, squeeze=False)
    drawn = set()
    for ax, (q, scale, ylabel, ptitle) in zip(axes.flat, panels):
        drawn |= quantity_panel(ax, ens, design, q, scale, ylabel, name)
        if ptitle:
            ax.set_title(ptitle, fontsize=9)
    if not drawn:
        plt.close(fig)
        raise Skip("no finite value of " + ", ".join(q for q, *_ in panels) + " in ensemble/points")
    against = "against polydispersity" if design.x == "delta" else "against friction (a single $\\delta$)"
    suptitle(fig, f"{title} {against}\n({note_of(ens)})")
    fig.tight_layout()
    return fig, drawn


def fig1(ens):
    ks = ens.scalar("ensemble", "k_stress")
    at = rf" at $\sigma_{{yy}}$ = {num(ks * GPA)} GPa" if np.isfinite(ks) else " at a fixed stress level"
    return quantity_figure(ens, FIG1, "Fig. 1: bulk modulus", [
        ("K_peak", GPA, r"$K$ at the limit-cycle peak [GPa]", r"Eq. (1), loading tangent at $\epsilon_{yy}^{max}$"),
        ("K_at_stress", GPA, r"$K$ at fixed $\sigma_{yy}$ [GPa]", "Eq. (1) on the loading branch" + at)],
        (1, 2), (10.5, 4.6))


def fig2(ens):
    return quantity_figure(ens, FIG2, "Fig. 2: coordination and porosity", [
        ("Z", 1.0, r"mean coordination $Z$ [1]", None),
        ("porosity", 1.0, "porosity at the peak [1]", None)], (2, 1), (6.4, 7.4), sharex=True)


def fig5(ens):
    return quantity_figure(ens, FIG5, "Fig. 5: interpenetration", [
        ("xi_av_over_Rav", 1.0, r"mean interpenetration $\xi_{av}/R_{av}$ [1]", None)], (1, 1), (6.4, 4.6))


def fig9(ens):
    return quantity_figure(ens, FIG9, "Fig. 9: anisotropies of Eqs. (2)-(3) (free $p$)", [
        ("long_a_n", 1.0, r"$a_n$, long contacts ($\ell > 2R_{av}$)", None),
        ("short_a_n", 1.0, r"$a_n$, short contacts ($\ell \leq 2R_{av}$)", None),
        ("long_a_t", 1.0, r"$a_t$, long contacts ($\ell > 2R_{av}$)", None),
        ("short_a_t", 1.0, r"$a_t$, short contacts ($\ell \leq 2R_{av}$)", None)], (2, 2), (10.5, 7.6), sharex=True)


# ----------------------------------------------------------------------------------------------
# Figs. 3, 7, 8 and the convergence: one panel per mu, one line per delta

def per_mu_grid(n_mu, rows, width, height, **kw):
    return plt.subplots(rows, n_mu, figsize=(width * n_mu + 0.8, height * rows + 0.9), squeeze=False, **kw)


def line_label(ens, d, mu, n_rows):
    """The legend label of one (delta, mu) line: delta, its runs, runs not stationary."""
    n = ens.runs_at(d, mu)
    note = runs_note([n] if n is not None else n_rows)
    return delta_label(d) + (f" ({note})" if note else "") + stationary_note(ens.not_stationary(d, mu))


def check_coverage(ens, t, name, table):
    """Says on stderr which (delta, mu) of ensemble/points the figure's table does not have."""
    p = ens.optional("ensemble/points", ("delta", "mu"))
    if p is None:
        return
    have = set(zip(key(t["delta"]).tolist(), key(t["mu"]).tolist()))
    for d, m in zip(key(p["delta"]).tolist(), key(p["mu"]).tolist()):
        if (d, m) not in have:
            say(name, f"delta = {num(d)}, mu = {num(m)} has no rows in {table}: not drawn")


def fig3(ens):
    cols = ("delta", "mu", "l_over_2rav", "fn_over_mean", "fn_over_mean_sem", "contacts", "runs")
    t = ens.table("ensemble/fn_by_length", cols)
    check_coverage(ens, t, FIG3, "ensemble/fn_by_length")
    mus, deltas = present(t, "mu"), present(t, "delta")
    cs = dict(zip(deltas, colours(len(deltas))))
    fig, axes = per_mu_grid(len(mus), 1, 4.9, 4.3, sharey=True)
    drawn, sparse = set(), False
    for ax, mu in zip(axes[0], mus):
        for d in deltas:
            m = (key(t["delta"]) == d) & (key(t["mu"]) == mu) & (t["contacts"] > 0) & np.isfinite(t["fn_over_mean"])
            if not m.any():
                continue
            well = m & (t["contacts"] >= MIN_BIN_CONTACTS)
            few = not well.any()
            use = m if few else well
            sparse |= few
            order = np.argsort(t["l_over_2rav"][use])
            x, y = t["l_over_2rav"][use][order], t["fn_over_mean"][use][order]
            e, n = t["fn_over_mean_sem"][use][order], t["runs"][use][order]
            label = line_label(ens, d, mu, n) + (f"; every bin < {MIN_BIN_CONTACTS} contacts" if few else "")
            ax.plot(x, y, "-o", ms=3.5, lw=1.2, color=cs[d], label=label)
            bars = sem_bars(e, n)
            if bars.any():
                ax.errorbar(x[bars], y[bars], yerr=e[bars], fmt="none", ecolor=cs[d], capsize=2, lw=0.9)
            drawn.add((d, mu))
        ax.axhline(1, ls="--", color="grey", lw=0.8)
        ax.axvline(1, ls="--", color="grey", lw=0.8)
        ax.set_xlabel(r"$\ell / 2R_{av}$")
        ax.set_title(mu_label(mu), fontsize=9.5)
        ax.grid(alpha=0.3)
        legend(ax, fontsize=7)
    axes[0][0].set_ylabel(r"$\langle F_n\rangle_\ell / \langle F_n\rangle$")
    if not drawn:
        plt.close(fig)
        raise Skip("ensemble/fn_by_length has no bin with contacts")
    suptitle(fig, f"Fig. 3: mean normal force by branch vector length, one panel per $\\mu$ present\n"
                  f"(bins with >= {MIN_BIN_CONTACTS} contacts; bars: standard error over the runs where "
                  "there are two or more)")
    fig.tight_layout()
    return fig, drawn


def orientation_fig(ens, name, col):
    normal = col == "fn_over_mean"
    cols = ("delta", "mu", "class", "phi_deg", col, col + "_sem", "contacts", "runs")
    t = ens.table("ensemble/orientation", cols)
    check_coverage(ens, t, name, "ensemble/orientation")
    mus, deltas = present(t, "mu"), present(t, "delta")
    cs = dict(zip(deltas, colours(len(deltas))))
    fig, axes = per_mu_grid(len(mus), 2, 4.9, 3.5, sharex=True, sharey="row")
    drawn = set()
    for j, mu in enumerate(mus):
        for row, (cls, what) in enumerate(((1, r"long contacts, $\ell > 2R_{av}$"),
                                           (2, r"short contacts, $\ell \leq 2R_{av}$"))):
            ax = axes[row][j]
            any_line = False
            for d in deltas:
                m = ((key(t["delta"]) == d) & (key(t["mu"]) == mu) & (t["class"] == cls) & (t["contacts"] > 0)
                     & np.isfinite(t[col]))
                if not m.any():
                    continue
                order = np.argsort(t["phi_deg"][m])
                x, y = t["phi_deg"][m][order], t[col][m][order]
                e, n = t[col + "_sem"][m][order], t["runs"][m][order]
                ax.plot(x, y, "-o", ms=3.5, lw=1.2, color=cs[d], label=line_label(ens, d, mu, n))
                bars = sem_bars(e, n)
                if bars.any():
                    ax.errorbar(x[bars], y[bars], yerr=e[bars], fmt="none", ecolor=cs[d], capsize=2, lw=0.9)
                drawn.add((d, mu))
                any_line = True
            if not any_line:
                no_data(ax, "no contacts of this class")
            ax.axhline(1 if normal else 0, color="#777777", lw=0.8, ls=":")
            ax.set_title(f"{what}, {mu_label(mu)}", fontsize=9.5)
            ax.grid(alpha=0.3)
            legend(ax, fontsize=7)
        axes[1][j].set_xlim(-90, 90)
        axes[1][j].set_xticks(np.arange(-90, 91, 30))
        axes[1][j].set_xlabel(r"contact angle $\phi$ from the loading axis $y$ [deg]")
    for row in range(2):
        axes[row][0].set_ylabel(r"$\langle F_n\rangle_\phi / \langle F_n\rangle$" if normal
                                else r"$\langle F_t\rangle_\phi / \langle F_n\rangle$")
    if not drawn:
        plt.close(fig)
        raise Skip("ensemble/orientation has no bin with contacts")
    suptitle(fig, ("Fig. 7: normal" if normal else "Fig. 8: tangential") + " force by contact orientation at "
             "the limit-cycle peak, one panel per $\\mu$ present\n(bars: standard error over the runs where there "
             "are two or more)")
    fig.tight_layout()
    return fig, drawn


def fig7(ens):
    return orientation_fig(ens, FIG7, "fn_over_mean")


def fig8(ens):
    return orientation_fig(ens, FIG8, "ft_over_mean")


def convergence(ens):
    cols = ("delta", "mu", "cycle", "loop_distance_mean", "loop_distance_sem", "runs")
    t = ens.table("ensemble/convergence", cols)
    check_coverage(ens, t, CONVERGENCE, "ensemble/convergence")
    mus, deltas = present(t, "mu"), present(t, "delta")
    cs = dict(zip(deltas, colours(len(deltas))))
    fig, axes = per_mu_grid(len(mus), 1, 4.9, 4.0, sharey=True)
    drawn = set()
    for ax, mu in zip(axes[0], mus):
        any_line = False
        for d in deltas:
            at = (key(t["delta"]) == d) & (key(t["mu"]) == mu)
            if not at.any():
                continue
            m = at & np.isfinite(t["loop_distance_mean"]) & (t["loop_distance_mean"] > 0)
            if not m.any():
                # One cycle only: no distance to a previous loop. Listed, so the delta is not lost.
                ax.plot([], [], ls="", label=delta_label(d) + ": a single cycle, no loop distance")
                say(CONVERGENCE, f"delta = {num(d)}, mu = {num(mu)}: no loop distance (a single cycle)")
                continue
            order = np.argsort(t["cycle"][m])
            x, y = t["cycle"][m][order], t["loop_distance_mean"][m][order]
            e, n = t["loop_distance_sem"][m][order], t["runs"][m][order]
            ax.plot(x, y, "-o", ms=3.5, lw=1.2, color=cs[d], label=line_label(ens, d, mu, n))
            bars = sem_bars(e, n)
            if bars.any():
                lower = np.minimum(e[bars], 0.9 * y[bars])   # a log axis: bars stay above zero
                ax.errorbar(x[bars], y[bars], yerr=[lower, e[bars]], fmt="none", ecolor=cs[d], capsize=2, lw=0.9)
            drawn.add((d, mu))
            any_line = True
        if any_line:
            ax.set_yscale("log")
        ax.set_xlabel("cycle")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))   # cycle numbers
        ax.set_title(mu_label(mu), fontsize=9.5)
        ax.grid(alpha=0.3, which="both")
        legend(ax, fontsize=7)
    axes[0][0].set_ylabel(r"mean RMS $\Delta\sigma_{yy}$ / max $|\sigma_{yy}|$ [1]")
    if not drawn:
        plt.close(fig)
        raise Skip("ensemble/convergence has no loop distance (every run has a single cycle)")
    suptitle(fig, "Convergence of the hysteresis loops: mean distance to the previous loop, one panel per "
             "$\\mu$ present\n(over the runs that reached the cycle; bars: standard error where there are two or more)")
    fig.tight_layout()
    return fig, drawn


BUILDERS = ((FIG1, fig1), (FIG2, fig2), (FIG3, fig3), (FIG5, fig5), (FIG7, fig7), (FIG8, fig8), (FIG9, fig9),
            (CONVERGENCE, convergence))


def draw_all(ens, out_dir, keep=False):
    """Draws every figure it can into out_dir. Returns (drawn, skipped): drawn maps a file name to
    {"delta": [...], "mu": [...], "figure": the Figure when keep, else None}; skipped maps a file
    name to the reason (also printed on stderr)."""
    os.makedirs(out_dir, exist_ok=True)
    drawn, skipped = {}, {}
    for name, build in BUILDERS:
        try:
            fig, pairs = build(ens)
        except Skip as why:
            skipped[name] = str(why)
            say(name, f"not written: {why}")
            continue
        fig.savefig(os.path.join(out_dir, name), dpi=DPI)
        plt.close(fig)
        drawn[name] = {"delta": sorted({d for d, _ in pairs}), "mu": sorted({m for _, m in pairs}),
                       "figure": fig if keep else None}
    return drawn, skipped


def main(d, keep=False):
    """d: DIR/analysis or DIR/analysis/results.h5; the figures go to DIR/analysis/figures."""
    ens = Ensemble.load(d)
    base = d if os.path.isdir(d) else os.path.dirname(os.path.abspath(d))
    return draw_all(ens, os.path.join(base, "figures"), keep=keep)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: plot_sweep.py DIR/analysis | DIR/analysis/results.h5", file=sys.stderr)
        sys.exit(2)
    try:
        main(sys.argv[1])
    except Exception as e:  # noqa: BLE001 - any failure: the data are written, say why
        print(f"plot_sweep.py: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(1)

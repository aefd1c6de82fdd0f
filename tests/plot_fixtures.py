"""Synthetic analysis directories for the figure scripts' tests, and what the tests read back
from the figures drawn.

The files are written in the layout of analyzer/output.cpp (write_report): every table as a group
/TABLE of float64 columns, each with its `units` attribute, and the group's attributes
`description` and `columns` (comma-separated, variable-length UTF-8 strings), the scalars as
attributes of /scalars/SECTION (values) and /scalars/SECTION/{error,unit,meaning}, the texts as
attributes of /texts/SECTION; one CSV per table (a slash in the name is a subdirectory, plain
column names, NaN as an empty field) with its units in the sidecar TABLE-columns.csv; and
summary.json. The sweep tables follow analyzer/ensemble.cpp (aggregate): ensemble/runs,
ensemble/points, ensemble/trend_delta/Q, ensemble/trend_mu/Q, ensemble/fn_by_length,
ensemble/orientation, ensemble/convergence. The numbers are made up, with the shapes of real runs.
"""
import importlib.util
import json
import os
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
from matplotlib.container import ErrorbarContainer  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.ticker import FixedLocator, MaxNLocator  # noqa: E402

sys.dont_write_bytecode = True   # importing the scripts leaves no __pycache__ in the source tree

HERE = os.path.dirname(os.path.abspath(__file__))
# The scripts under test: analyzer/ of this tree, or GS_PLOT_SCRIPTS_DIR (e.g. an older version).
SCRIPTS = os.environ.get("GS_PLOT_SCRIPTS_DIR") or os.path.join(os.path.dirname(HERE), "analyzer")

# ensemble.cpp's ensemble_quantities(), in its order.
QUANTITIES = ["K_peak", "K_peak_unloading", "K_2d_peak", "K_at_stress", "alpha", "sigma_yy_peak", "Z",
              "Z_without_rattlers", "rattler_fraction", "porosity", "xi_av_over_Rav", "limit_cycle", "cycles",
              "last_loop_distance", "last_loop_area", "long_fraction", "long_load_fraction", "long_among_strong",
              "mean_fn_long", "mean_fn_short", "fn_length_slope", "all_a_n", "all_a_t", "long_a_n", "long_a_t",
              "short_a_n", "short_a_t", "long_p_n", "long_p_t", "short_p_n", "short_p_t", "all_p_n", "all_p_t",
              "long_a_n_p2", "long_a_t_p2", "short_a_n_p2", "short_a_t_p2", "short_spans_y",
              "short_largest_fraction_network", "short_clusters", "long_spans_y"]
UNITS = {"K_peak": "Pa", "K_peak_unloading": "Pa", "K_2d_peak": "Pa", "K_at_stress": "Pa", "sigma_yy_peak": "Pa",
         "last_loop_area": "J/m^3"}
TRENDS = ["K_peak", "K_at_stress", "K_peak_unloading", "Z", "porosity", "xi_av_over_Rav", "long_a_n", "long_a_t",
          "short_a_n", "short_a_t", "alpha"]


# ----------------------------------------------------------------------------------------------
# Writing (output.cpp's layout)

class Table:
    def __init__(self, description=""):
        self.description = description
        self.names, self.units, self.columns = [], [], []

    def add(self, name, unit, values):
        self.names.append(name)
        self.units.append(unit)
        self.columns.append(np.asarray(values, dtype=float))
        return self


def write_analysis(d, tables, scalars=None, texts=None):
    """tables {name: Table}; scalars {section: {name: (value, error or None, unit, meaning)}};
    texts {section: {name: text}}. Writes d/results.h5, d/NAME.csv and d/summary.json."""
    os.makedirs(d, exist_ok=True)
    scalars, texts = scalars or {}, texts or {}
    for name, t in tables.items():
        path = os.path.join(d, name + ".csv")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write(",".join(t.names) + "\n")
            for row in range(len(t.columns[0]) if t.columns else 0):
                f.write(",".join("" if np.isnan(c[row]) else f"{c[row]:.17g}" for c in t.columns) + "\n")
        with open(path[:-4] + "-columns.csv", "w") as f:
            f.write("column,unit,description\n" + "".join(f"{n},{u},\n" for n, u in zip(t.names, t.units)))
    with h5py.File(os.path.join(d, "results.h5"), "w") as f:
        f.attrs["content"] = "granular-analyze results: tables as groups of columns, scalars as attributes"
        f.attrs["format"] = "granular-solids-checkpoint"
        f.attrs["format_version"] = np.int64(2)
        f.attrs["state_digest"] = "0" * 32   # not verified by the scripts
        for name, t in tables.items():
            g = f.require_group(name)
            g.attrs["description"] = t.description
            g.attrs["columns"] = ",".join(t.names)
            for n, u, c in zip(t.names, t.units, t.columns):
                g.create_dataset(n, data=c, dtype="<f8").attrs["units"] = u
        for section, values in scalars.items():
            base = "scalars/" + section
            groups = {part: f.require_group(base + part) for part in ("", "/error", "/unit", "/meaning")}
            for name, (v, e, unit, meaning) in values.items():
                groups[""].attrs[name] = float(v)
                groups["/error"].attrs[name] = float("nan") if e is None else float(e)
                groups["/unit"].attrs[name] = unit
                groups["/meaning"].attrs[name] = meaning
        for section, values in texts.items():
            g = f.require_group("texts/" + section)
            for name, text in values.items():
                g.attrs[name] = text

    def finite(v):
        return float(v) if v is not None and np.isfinite(v) else None

    summary = {"format": "granular-solids-analysis", "format_version": 1,
               "sections": {s: {n: {"value": finite(v), "error": finite(e), "unit": u, "meaning": m}
                                for n, (v, e, u, m) in vals.items()} for s, vals in scalars.items()},
               "texts": texts,
               "tables": {n: {"description": t.description, "rows": len(t.columns[0]) if t.columns else 0,
                              "csv": n + ".csv", "csv_columns": n + "-columns.csv", "hdf5": "results.h5:/" + n,
                              "columns": [{"name": a, "unit": b} for a, b in zip(t.names, t.units)]}
                          for n, t in tables.items()}}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)


def remove_tables(d, names):
    """Deletes tables from a written analysis (results.h5 and CSV), as an older analyzer would lack them."""
    with h5py.File(os.path.join(d, "results.h5"), "a") as f:
        for n in names:
            if n in f:
                del f[n]
    for n in names:
        for p in (os.path.join(d, n + ".csv"), os.path.join(d, n + "-columns.csv")):
            if os.path.exists(p):
                os.remove(p)


# ----------------------------------------------------------------------------------------------
# A sweep's ensemble analysis (ensemble.cpp's tables)

def _stats(v):
    v = np.asarray([x for x in v if np.isfinite(x)], dtype=float)
    if len(v) == 0:
        return np.nan, np.nan, np.nan
    if len(v) < 2:
        return v.mean(), np.nan, np.nan
    sd = v.std(ddof=1)
    return v.mean(), sd, sd / np.sqrt(len(v))


def _run_values(rng, d, m, cycles, stationary):
    q = {
        "K_peak": 1.2e11 - 2e10 * d - 3e10 * m + rng.normal(0, 2e9),
        "alpha": 0.24 + rng.normal(0, 0.01), "sigma_yy_peak": 1.7e10 + rng.normal(0, 3e8),
        "Z": 4.8 - 0.9 * d - 0.5 * m + rng.normal(0, 0.05), "rattler_fraction": 0.005,
        "porosity": 0.085 + 0.01 * m + rng.normal(0, 0.001), "xi_av_over_Rav": 0.09 + 0.02 * m + rng.normal(0, 0.003),
        "limit_cycle": float(cycles) if stationary else np.nan, "cycles": float(cycles),
        "last_loop_distance": 0.004, "last_loop_area": 6.5e7,
        "long_a_n": 0.5 + 0.3 * d + rng.normal(0, 0.03), "short_a_n": 0.6 - 0.4 * d + rng.normal(0, 0.03),
        "long_a_t": 0.3 + 0.05 * d + rng.normal(0, 0.01), "short_a_t": 0.3 - 0.1 * d + rng.normal(0, 0.01),
    }
    q["K_peak_unloading"], q["K_2d_peak"], q["K_at_stress"] = 0.9 * q["K_peak"], 1.15 * q["K_peak"], 0.85 * q["K_peak"]
    q["Z_without_rattlers"] = q["Z"] + 0.02
    for n in QUANTITIES:
        q.setdefault(n, 0.5 + 0.2 * d + rng.normal(0, 0.02))
    return q


def _slope(x, y):
    """Least-squares line: (slope, its standard error or NaN with two points or fewer, intercept)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    c1, c0 = np.polyfit(x, y, 1)
    if len(x) <= 2:
        return c1, np.nan, c0
    s2 = np.sum((y - c0 - c1 * x) ** 2) / (len(x) - 2)
    return c1, np.sqrt(s2 / np.sum((x - x.mean()) ** 2)), c0


def sweep_tables(deltas, mus, packings, not_stationary=(), flags=None, seed=1):
    """The ensemble tables of a design deltas x mus x packings. not_stationary: (delta, mu, packing)
    of runs that did not become stationary; flags: where that is recorded, a subset of
    {"runs", "points"} (ensemble/runs `stationary`, ensemble/points `runs_stationary`), or None."""
    rng = np.random.default_rng(seed)
    flags = set(flags or ())
    runs = []   # (delta, mu, packing, cycles, stationary, values)
    for p in range(1, packings + 1):          # seed-major, as granular-sweep orders its points
        for d in deltas:
            for m in mus:
                cycles = 3 + (p + int(round(10 * d))) % 3
                st = (d, m, p) not in set(not_stationary)
                runs.append((d, m, p, cycles, st, _run_values(rng, d, m, cycles, st)))
    tables = {}
    t = Table("one row per run: its (delta, mu) and the ensemble quantities")
    t.add("run", "1", range(len(runs))).add("delta", "1", [r[0] for r in runs]).add("mu", "1", [r[1] for r in runs])
    for q in QUANTITIES:
        t.add(q, UNITS.get(q, "1"), [r[5][q] for r in runs])
    if "runs" in flags:
        t.add("stationary", "1", [1.0 if r[4] else 0.0 for r in runs])
    tables["ensemble/runs"] = t

    keys = sorted({(r[0], r[1]) for r in runs})   # std::map order of (delta, mu)
    members = {k: [r for r in runs if (r[0], r[1]) == k] for k in keys}
    t = Table("one row per (delta, mu): number of runs, and per quantity the mean over the runs, the sample standard "
              "deviation and the standard error of the mean (std / sqrt(runs))")
    t.add("delta", "1", [k[0] for k in keys]).add("mu", "1", [k[1] for k in keys])
    t.add("runs", "1", [len(members[k]) for k in keys])
    for q in QUANTITIES:
        s = [_stats([r[5][q] for r in members[k]]) for k in keys]
        u = UNITS.get(q, "1")
        t.add(q + "_mean", u, [v[0] for v in s]).add(q + "_std", u, [v[1] for v in s]).add(q + "_sem", u,
                                                                                           [v[2] for v in s])
    if "points" in flags:
        t.add("runs_stationary", "1", [sum(r[4] for r in members[k]) for k in keys])
    tables["ensemble/points"] = t

    for q in TRENDS:
        for along, fixed_name, group_of, x_of in (("delta", "mu", lambda r: r[1], lambda r: r[0]),
                                                  ("mu", "delta", lambda r: r[0], lambda r: r[1])):
            t = Table(f"least-squares slope of {q} against {along}, per {fixed_name} over the runs")
            rows = []
            for fixed in sorted({group_of(r) for r in runs}):
                line = [r for r in runs if group_of(r) == fixed]
                xs = [x_of(r) for r in line]
                if len(set(xs)) < 2:
                    continue
                s, se, c0 = _slope(xs, [r[5][q] for r in line])
                rows.append((fixed, s, se, c0, len(line), len(set(xs))))
            u = UNITS.get(q, "1")
            t.add(fixed_name, "1", [r[0] for r in rows]).add("slope", u, [r[1] for r in rows])
            t.add("slope_error", u, [r[2] for r in rows]).add("intercept", u, [r[3] for r in rows])
            t.add("runs", "1", [r[4] for r in rows]).add("distinct_x", "1", [r[5] for r in rows])
            tables[f"ensemble/trend_{along}/{q}"] = t

    def pooled(n_runs, value, spread):
        mean = value + rng.normal(0, spread)
        return mean, (spread / np.sqrt(n_runs) if n_runs >= 2 else np.nan)

    t = Table("Fig. 3 per (delta, mu): <Fn>_l/<Fn> pooled over the runs on common bins of l/2Rav")
    cols = {c: [] for c in ("delta", "mu", "l_over_2rav", "fn_over_mean", "fn_over_mean_sem", "contacts", "runs")}
    for d, m in keys:
        n = len(members[(d, m)])
        lo, hi = int(10 - 6 * d), int(22 + 8 * d)   # wider length range at larger delta
        for b in range(lo, hi):
            l = (b + 0.5) * 0.05
            runs_here = n if lo < b < hi - 1 else max(1, n - 1)
            f, e = pooled(runs_here, 1 + 2 * (d - 0.3) * (l - 1), 0.05)
            for c, v in zip(cols, (d, m, l, f, e, 3 if b in (lo, hi - 1) else 20 + 5 * n, runs_here)):
                cols[c].append(v)
    for c, v in cols.items():
        t.add(c, "1", v)
    tables["ensemble/fn_by_length"] = t

    t = Table("Figs. 7-8 per (delta, mu) and class (1 long, 2 short)")
    cols = {c: [] for c in ("delta", "mu", "class", "phi_deg", "fn_over_mean", "fn_over_mean_sem", "ft_over_mean",
                            "ft_over_mean_sem", "contacts", "runs")}
    for d, m in keys:
        n = len(members[(d, m)])
        for cls in (1, 2):
            for phi in np.arange(-85.0, 86.0, 10.0):
                a = np.deg2rad(phi)
                fn, fne = pooled(n, 1 + (0.6 if cls == 1 else 0.3) * np.cos(2 * a), 0.04)
                ft, fte = pooled(n, (0.3 + m) * np.sin(2 * a) * 0.5, 0.02)
                for c, v in zip(cols, (d, m, cls, phi, fn, fne, ft, fte, 10 * n, n)):
                    cols[c].append(v)
    for c, v in cols.items():
        t.add(c, "deg" if c == "phi_deg" else "1", v)
    tables["ensemble/orientation"] = t

    t = Table("convergence per (delta, mu) and cycle")
    cols = {c: [] for c in ("delta", "mu", "cycle", "loop_distance_mean", "loop_distance_sem", "loop_area_mean",
                            "sigma_yy_peak_mean", "runs")}
    for d, m in keys:
        for c in range(1, max(r[3] for r in members[(d, m)]) + 1):
            reached = [r for r in members[(d, m)] if r[3] >= c]
            dist, e = pooled(len(reached), 0.02 * 0.5 ** (c - 2), 0.001) if c > 1 else (np.nan, np.nan)
            for col, v in zip(cols, (d, m, c, dist, e, 9e7 * 0.9 ** c, 1.7e10, len(reached))):
                cols[col].append(v)
    units = {"loop_area_mean": "J/m^3", "sigma_yy_peak_mean": "Pa"}
    for c, v in cols.items():
        t.add(c, units.get(c, "1"), v)
    tables["ensemble/convergence"] = t

    k_stress = 0.5 * min(r[5]["sigma_yy_peak"] for r in runs)
    scalars = {"ensemble": {"runs": (len(runs), None, "1", "runs analysed"),
                            "points": (len(keys), None, "1", "distinct (delta, mu)"),
                            "k_stress": (k_stress, None, "Pa", "sigma_yy at which K_at_stress is read")}}
    texts = {"runs": {str(i): f"delta{r[0]:g}_mu{r[1]:g}_seed{r[2]:02d}" for i, r in enumerate(runs)},
             "ensemble": {"errors": "_std: sample standard deviation; _sem: standard error of the mean"}}
    return tables, scalars, texts


def write_sweep(d, *args, **kw):
    tables, scalars, texts = sweep_tables(*args, **kw)
    write_analysis(d, tables, scalars, texts)
    return d


# ----------------------------------------------------------------------------------------------
# One run's analysis (the tables plot.py and plot_network.py's fabric rose read)

def run_tables(cycles=14, delta=0.45, mu=0.5, grains=200, samples=100, seed=2):
    """hysteresis/loops and /cycles, modulus/curves and /fit, fabric/rose and /tensor, and the
    scalars the figures read. As in real runs, the unloading branch of sigma_xx lies above its
    loading branch and that of sigma_yy below."""
    rng = np.random.default_rng(seed)
    eps = np.linspace(0, 0.1, samples + 1)
    loops = {c: [] for c in ("cycle", "phase", "eps_yy", "sigma_xx", "sigma_yy", "porosity")}
    curves = {c: [] for c in ("cycle", "branch", "eps_yy", "sigma_yy", "sigma_xx", "K", "K_2d")}
    rows = {c: [] for c in ("cycle", "loop_area", "sigma_yy_peak", "sigma_xx_at_peak", "porosity_at_peak",
                            "residual_porosity", "loop_distance")}
    previous = None
    for c in range(1, cycles + 1):
        shift = 0.3e9 / c
        branches = []
        for phase in (1, 2):
            e = eps if phase == 1 else eps[::-1]
            syy = 1e9 + 1.4e11 * e + 3e11 * e ** 2 + shift - (3e11 * e * (0.1 - e) if phase == 2 else 0)
            sxx = 1.5e9 + 4e10 * e + 1e11 * e ** 2 + (2e11 * e * (0.1 - e) if phase == 2 else 0)
            por = 0.15 - 0.6 * e
            branches.append((e, syy, sxx))
            for k, v in zip(loops, (np.full_like(e, c), np.full_like(e, phase), e, sxx, syy, por)):
                loops[k] += list(v)
            k_eq1 = (np.gradient(syy, e) + 2 * np.gradient(sxx, e)) / 3
            k_2d = (np.gradient(syy, e) + np.gradient(sxx, e)) / 2
            for k, v in zip(curves, (np.full_like(e, c), np.full_like(e, phase), e, syy, sxx, k_eq1, k_2d)):
                curves[k] += list(v)
        load = branches[0][1]
        dist = np.nan if previous is None else np.sqrt(np.mean((load - previous) ** 2)) / np.max(np.abs(load))
        previous = load
        area = np.trapz(branches[0][1], eps) - np.trapz(branches[1][1][::-1], eps)
        for k, v in zip(rows, (c, area, load.max(), branches[0][2][-1], 0.09, 0.15, dist)):
            rows[k].append(v)
    tables = {}
    t = Table("one row per loop")
    for k, v in loops.items():
        t.add(k, {"sigma_xx": "Pa", "sigma_yy": "Pa"}.get(k, "1"), v)
    tables["hysteresis/loops"] = t
    t = Table("per cycle")
    for k, v in rows.items():
        t.add(k, {"loop_area": "J/m^3", "sigma_yy_peak": "Pa", "sigma_xx_at_peak": "Pa"}.get(k, "1"), v)
    tables["hysteresis/cycles"] = t
    t = Table("K along both branches of every loop")
    for k, v in curves.items():
        t.add(k, "Pa" if k in ("sigma_yy", "sigma_xx", "K", "K_2d") else "1", v)
    tables["modulus/curves"] = t
    peak = max(rows["sigma_yy_peak"])
    s = np.geomspace(0.1 * peak, peak, 50)
    alpha, k0 = 0.25, 1.2e11 / peak ** 0.25
    tables["modulus/fit"] = Table("fit").add("sigma_yy", "Pa", s).add("K_fit", "Pa", k0 * s ** alpha)

    phi = np.arange(-85.0, 86.0, 10.0)
    classes = (("all", 0.02, 29.0), ("long", 0.09, -88.0), ("short", 0.10, 11.0), ("strong", 0.97, -1.0),
               ("weak", 0.70, 88.0))
    rose = Table("contact-orientation rose").add("phi_deg", "deg", phi)
    tensor = {c: [] for c in ("class", "a_c", "phi_c_deg", "xx", "xy", "yy", "contacts")}
    for k, (name, a_c, phi_c) in enumerate(classes):
        dens = np.clip(1 + a_c * np.cos(2 * np.deg2rad(phi - phi_c)) + rng.normal(0, 0.15, len(phi)), 0.05, None)
        rose.add("density_" + name, "1", dens).add("count_" + name, "1", np.round(20 * dens))
        for key_, v in zip(tensor, (k, a_c, phi_c, 0.5, 0.0, 0.5, 200)):
            tensor[key_].append(v)
    tables["fabric/rose"] = rose
    t = Table("contact-fabric tensor <n n> by class")
    for k, v in tensor.items():
        t.add(k, "deg" if k == "phi_c_deg" else "1", v)
    tables["fabric/tensor"] = t

    scalars = {
        "run": {"polydispersity": (delta, None, "1", "delta"), "friction": (mu, None, "1", "mu"),
                "grains": (grains, None, "1", "grains"), "analysed_cycle": (cycles, None, "1", "cycle")},
        "modulus": {"cycle": (cycles, None, "1", "analysed cycle"), "alpha": (alpha, 0.002, "1", "exponent"),
                    "K0": (k0, None, "Pa^(1-alpha)", "prefactor"), "fit_sigma_min": (0.1 * peak, None, "Pa", ""),
                    "fit_sigma_max": (peak, None, "Pa", ""), "K_peak": (1.2e11, 1e8, "Pa", "K at the peak"),
                    "sigma_yy_peak": (peak, None, "Pa", "peak stress")},
        "hysteresis": {"tolerance": (5e-3, None, "1", "tolerance"),
                       "limit_cycle": (cycles if cycles > 1 else np.nan, None, "1", "limit cycle")},
    }
    return tables, scalars, {}


def write_run(d, **kw):
    tables, scalars, texts = run_tables(**kw)
    write_analysis(d, tables, scalars, texts)
    return d


# ----------------------------------------------------------------------------------------------
# Running a script in this process and keeping the figures it saves

def load_script(name):
    """Imports SCRIPTS/name as a fresh module (not the one a previous test imported)."""
    path = os.path.join(SCRIPTS, name)
    spec = importlib.util.spec_from_file_location(name[:-3] + "_under_test", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class SavedFigures:
    """Within the block every Figure.savefig is recorded: {file name: the Figure}."""

    def __init__(self):
        self.figures = {}

    def __enter__(self):
        self._orig = Figure.savefig
        saved = self.figures
        orig = self._orig

        def savefig(fig, fname, *a, **kw):
            saved[os.path.basename(str(fname))] = fig
            return orig(fig, fname, *a, **kw)

        Figure.savefig = savefig
        return self

    def __exit__(self, *exc):
        Figure.savefig = self._orig
        return False


# ----------------------------------------------------------------------------------------------
# Reading figures back

def data_axes(fig):
    """The figure's plotting axes (not colour bars)."""
    return [ax for ax in fig.axes if not hasattr(ax, "_colorbar")]


def legend_texts(fig):
    out = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is not None:
            out += [t.get_text() for t in leg.get_texts()]
            out.append(leg.get_title().get_text())
    for leg in fig.legends:
        out += [t.get_text() for t in leg.get_texts()]
    return [t for t in out if t]


def all_texts(fig):
    """Every text drawn: titles, labels, tick labels, legends, free texts."""
    out = [t.get_text() for t in fig.texts]
    if getattr(fig, "_suptitle", None) is not None:
        out.append(fig._suptitle.get_text())
    for ax in fig.axes:
        out += [ax.get_title(loc) for loc in ("left", "center", "right")]
        out += [ax.get_xlabel(), ax.get_ylabel()]
        out += [t.get_text() for t in ax.get_xticklabels() + ax.get_yticklabels()]
        out += [t.get_text() for t in ax.texts]
    out += legend_texts(fig)
    return [t for t in out if t]


def data_lines(ax):
    """Lines in data coordinates with at least one finite point (not axhline/axvline)."""
    out = []
    for line in ax.get_lines():
        if line.get_transform() is not ax.transData:
            continue
        x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
        if len(x) and np.isfinite(x).any() and np.isfinite(y).any():
            out.append(line)
    return out


def has_data(ax):
    if data_lines(ax):
        return True
    if any(len(p.get_paths()) for p in ax.collections):
        return True
    return any(len(c) for c in ax.containers)


def errorbar_containers(fig):
    return [c for ax in data_axes(fig) for c in ax.containers if isinstance(c, ErrorbarContainer)]


NAN = re.compile(r"(?<![a-z])nan(?![a-z])", re.IGNORECASE)
NUMBER = r"([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?)"
DELTA = re.compile(r"(?:\\delta\$?|\bdelta)\s*=\s*" + NUMBER + r"\s*%")
MU = re.compile(r"(?:\\mu\$?|\bmu)\s*=\s*" + NUMBER)


def values_shown(fig):
    """(delta values in %, mu values) a figure shows: those written 'delta = X %' and 'mu = Y' in
    its texts, and the x data of axes whose x label is delta or mu."""
    deltas, mus = set(), set()
    for text in all_texts(fig):
        deltas |= {round(float(v), 6) for v in DELTA.findall(text)}
        mus |= {round(float(v), 6) for v in MU.findall(text)}
    for ax in data_axes(fig):
        label = ax.get_xlabel()
        if not label:   # shared x: the label sits on the bottom row only
            label = next((a.get_xlabel() for a in data_axes(fig) if a.get_xlabel()
                          and a.get_shared_x_axes().joined(a, ax)), "")
        target = deltas if "delta" in label else mus if re.search(r"\\mu|\bmu\b|friction", label) else None
        if target is None:
            continue
        for line in data_lines(ax):
            x = np.asarray(line.get_xdata(), float)
            target |= {round(float(v), 6) for v in x[np.isfinite(x)]}
    return deltas, mus


def cycle_axes(fig):
    """(axes, 'x' or 'y') of every axis labelled 'cycle' (colour bars included)."""
    out = []
    for ax in fig.axes:
        for which in ("x", "y"):
            axis = ax.xaxis if which == "x" else ax.yaxis
            if axis.get_label().get_text().strip().lower() == "cycle":
                out.append((ax, which))
    return out


def integer_tick_problems(fig, name):
    """Why a cycle axis of the figure does not have integer ticks only (empty: it does)."""
    problems = []
    fig.canvas.draw()
    for ax, which in cycle_axes(fig):
        axis = ax.xaxis if which == "x" else ax.yaxis
        loc = axis.get_major_locator()
        if not ((isinstance(loc, MaxNLocator) and loc._integer) or isinstance(loc, FixedLocator)):
            problems.append(f"{name}: the cycle axis ({which}) uses {type(loc).__name__}"
                            f"{'' if not isinstance(loc, MaxNLocator) else ' without integer=True'}")
        lo, hi = sorted(ax.get_xlim() if which == "x" else ax.get_ylim())
        ticks = [t for t in (ax.get_xticks() if which == "x" else ax.get_yticks()) if lo - 1e-9 <= t <= hi + 1e-9]
        bad = [t for t in ticks if abs(t - round(t)) > 1e-9]
        if bad:
            problems.append(f"{name}: the cycle axis ({which}) has non-integer ticks {bad}")
    return problems


def clipped_texts(fig):
    """Titles and legends that reach beyond the figure's edge (cut off in the PNG)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    items = list(fig.texts) + ([fig._suptitle] if getattr(fig, "_suptitle", None) is not None else [])
    for ax in fig.axes:
        items += [ax.title, ax._left_title, ax._right_title]
        if ax.get_legend() is not None:
            items.append(ax.get_legend())
    out = []
    for item in items:
        if not item.get_visible() or (hasattr(item, "get_text") and not item.get_text()):
            continue
        b = item.get_window_extent(renderer)
        if b.x0 < box.x0 - 2 or b.x1 > box.x1 + 2 or b.y0 < box.y0 - 2 or b.y1 > box.y1 + 2:
            out.append(item.get_text() if hasattr(item, "get_text") else "a legend")
    return out

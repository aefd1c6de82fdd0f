#!/usr/bin/env python3
"""analyzer/plot_sweep.py draws, for any sweep design, exactly the (delta, mu) values of the
ensemble tables, never an empty figure, no 'nan', no error bar where the standard error is
undefined, runs not stationary marked, and skips (with a message) a figure whose table is missing.

    python3 tests/test_plot_sweep.py CASE        (CASE: one of CASES below; exit 0 pass, 1 fail)

GS_PLOT_SCRIPTS_DIR=DIR runs the checks against DIR/plot_sweep.py instead of analyzer/'s (an
older version, to see the checks fail). The synthetic analyses: tests/plot_fixtures.py.
"""
import contextlib
import io
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_fixtures as fx  # noqa: E402

SINGLE_RUN = re.compile(r"\bsingle run\b(?!s)")   # the legend of a one-run point ('single runs' is the dots)

FIGURES = ["fig1_bulk_modulus.png", "fig2_coordination_porosity.png", "fig3_fn_by_length.png",
           "fig5_interpenetration.png", "fig7_fn_orientation.png", "fig8_ft_orientation.png", "fig9_anisotropy.png",
           "convergence.png"]


def run_in_process(d):
    """plot_sweep.main(d) in this process: ({file: Figure}, stderr text, exception or None)."""
    module = fx.load_script("plot_sweep.py")
    err = io.StringIO()
    raised = None
    with fx.SavedFigures() as saved, contextlib.redirect_stderr(err):
        try:
            module.main(d)
        except Exception as e:  # noqa: BLE001 - the failure is what the test reports
            raised = e
    return saved.figures, err.getvalue(), raised


def run_cli(d):
    """python3 plot_sweep.py d, as granular-analyze --sweep runs it: (exit status, stderr)."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run([sys.executable, os.path.join(fx.SCRIPTS, "plot_sweep.py"), d], capture_output=True,
                       text=True, env=env, timeout=600)
    return p.returncode, p.stderr


def check_figures(figures, expect_names, deltas, mus, every_panel_has_data=True):
    """The checks every sweep figure must pass; returns the problems found."""
    problems = []
    want_d = {round(100 * d, 6) for d in deltas}
    want_m = {round(m, 6) for m in mus}
    missing = [n for n in expect_names if n not in figures]
    if missing:
        problems.append(f"not written: {', '.join(missing)}")
    for name in expect_names:
        fig = figures.get(name)
        if fig is None:
            continue
        axes = fx.data_axes(fig)
        empty = [i for i, ax in enumerate(axes) if not fx.has_data(ax)]
        if len(empty) == len(axes):
            problems.append(f"{name}: empty figure (no data in any panel)")
        elif empty and every_panel_has_data:
            problems.append(f"{name}: panels {empty} of {len(axes)} have no data")
        nan = [t for t in fx.all_texts(fig) if fx.NAN.search(t)]
        if nan:
            problems.append(f"{name}: 'nan' in the text(s) {nan}")
        shown_d, shown_m = fx.values_shown(fig)
        if shown_d != want_d:
            problems.append(f"{name}: shows delta {sorted(shown_d)} %, the tables have {sorted(want_d)} %")
        if shown_m != want_m:
            problems.append(f"{name}: shows mu {sorted(shown_m)}, the tables have {sorted(want_m)}")
        problems += fx.integer_tick_problems(fig, name)
        cut = fx.clipped_texts(fig)
        if cut:
            problems.append(f"{name}: cut off at the figure's edge: {cut}")
    return problems


def case_two_delta_one_mu():
    """(a) 2 delta x 1 mu at mu = 0.5, one packing per point, delta values not in the paper."""
    deltas, mus = [0.15, 0.45], [0.5]
    with tempfile.TemporaryDirectory() as tmp:
        d = fx.write_sweep(os.path.join(tmp, "analysis"), deltas, mus, 1)
        figures, err, raised = run_in_process(d)
        problems = [f"main raised {type(raised).__name__}: {raised}"] if raised else []
        problems += check_figures(figures, FIGURES, deltas, mus)
        for name, fig in figures.items():
            bars = fx.errorbar_containers(fig)
            if bars:
                problems.append(f"{name}: {len(bars)} error bar set(s) drawn, but every point is a single run "
                                "(the standard error is undefined)")
            if not any(SINGLE_RUN.search(t) for t in fx.legend_texts(fig)):
                problems.append(f"{name}: no legend says 'single run' (legend: {fx.legend_texts(fig)})")
            if any("not stationary" in t for t in fx.all_texts(fig)):
                problems.append(f"{name}: mentions runs not stationary, but the tables have no stationary flag")
        rc, cli_err = run_cli(d)
        if rc != 0:
            problems.append(f"the command line exits {rc}: {cli_err.strip()}")
        on_disk = sorted(os.listdir(os.path.join(d, "figures"))) if os.path.isdir(os.path.join(d, "figures")) else []
        if on_disk != sorted(FIGURES):
            problems.append(f"figures on disk {on_disk}, expected {sorted(FIGURES)}")
    return problems


def case_three_by_two():
    """(b) 3 delta x 2 mu x 3 packings, one run not stationary (flag in ensemble/runs and points)."""
    deltas, mus = [0.1, 0.35, 0.6], [0.2, 0.4]
    with tempfile.TemporaryDirectory() as tmp:
        d = fx.write_sweep(os.path.join(tmp, "analysis"), deltas, mus, 3, not_stationary=[(0.6, 0.4, 2)],
                           flags={"runs", "points"})
        figures, err, raised = run_in_process(d)
        problems = [f"main raised {type(raised).__name__}: {raised}"] if raised else []
        problems += check_figures(figures, FIGURES, deltas, mus)
        fig1 = figures.get("fig1_bulk_modulus.png")
        if fig1 is not None:
            if not fx.errorbar_containers(fig1):
                problems.append("fig1_bulk_modulus.png: no error bars, though every point has 3 runs")
            marks = [line for ax in fx.data_axes(fig1) for line in fx.data_lines(ax) if line.get_marker() == "x"]
            if not marks:
                problems.append("fig1_bulk_modulus.png: the run that did not become stationary is not marked (x)")
        for name in ("fig1_bulk_modulus.png", "fig3_fn_by_length.png", "fig7_fn_orientation.png", "convergence.png"):
            fig = figures.get(name)
            if fig is not None and not any("not stationary" in t for t in fx.legend_texts(fig)):
                problems.append(f"{name}: no legend names the run that did not become stationary")
        for name, fig in figures.items():
            if any(SINGLE_RUN.search(t) for t in fx.legend_texts(fig)):
                problems.append(f"{name}: says 'single run' though every point has 3 runs")
        rc, cli_err = run_cli(d)
        if rc != 0:
            problems.append(f"the command line exits {rc}: {cli_err.strip()}")
    return problems


def case_one_delta_three_mu():
    """A single delta and three mu: the per-point figures are drawn against mu."""
    deltas, mus = [0.25], [0.1, 0.3, 0.5]
    with tempfile.TemporaryDirectory() as tmp:
        d = fx.write_sweep(os.path.join(tmp, "analysis"), deltas, mus, 2)
        figures, err, raised = run_in_process(d)
        problems = [f"main raised {type(raised).__name__}: {raised}"] if raised else []
        problems += check_figures(figures, FIGURES, deltas, mus)
    return problems


def case_missing_tables():
    """A table missing (or empty) skips the figures that need it, with a message; the rest are drawn.
    The stationary flag only in ensemble/points (runs_stationary)."""
    deltas, mus = [0.1, 0.35, 0.6], [0.2, 0.4]
    problems = []
    subcases = [
        (["ensemble/orientation", "ensemble/convergence"], ["fig7_fn_orientation.png", "fig8_ft_orientation.png",
                                                            "convergence.png"]),
        (["ensemble/points", "ensemble/runs"], ["fig1_bulk_modulus.png", "fig2_coordination_porosity.png",
                                                "fig5_interpenetration.png", "fig9_anisotropy.png"]),
    ]
    for removed, skipped in subcases:
        with tempfile.TemporaryDirectory() as tmp:
            d = fx.write_sweep(os.path.join(tmp, "analysis"), deltas, mus, 3, not_stationary=[(0.1, 0.2, 1)],
                               flags={"points"})
            fx.remove_tables(d, removed)
            figures, err, raised = run_in_process(d)
            tag = f"without {', '.join(removed)}"
            if raised:
                problems.append(f"{tag}: main raised {type(raised).__name__}: {raised}")
            drawn = [n for n in FIGURES if n not in skipped]
            problems += [f"{tag}: {p}" for p in check_figures(figures, drawn, deltas, mus)]
            for name in skipped:
                if name in figures:
                    problems.append(f"{tag}: {name} written although its table is missing")
                lines = [ln for ln in err.splitlines() if name in ln]
                if not lines:
                    problems.append(f"{tag}: nothing on stderr says {name} was skipped (stderr: {err.strip()!r})")
                elif not any(t in ln for ln in lines for t in removed):
                    problems.append(f"{tag}: the message for {name} does not name the missing table: {lines}")
            if "ensemble/points" not in removed:
                fig1 = figures.get("fig1_bulk_modulus.png")
                if fig1 is not None and not any("not stationary" in t for t in fx.legend_texts(fig1)):
                    problems.append(f"{tag}: fig1's legend does not name the point whose run is not stationary "
                                    "(ensemble/points runs_stationary)")
                marks = [ln for ax in fx.data_axes(fig1 or fx.Figure()) for ln in fx.data_lines(ax)
                         if ln.get_marker() in ("x", "s")]
                if fig1 is not None and not marks:
                    problems.append(f"{tag}: fig1 draws no mark (x or square) at the point whose run is not "
                                    "stationary (ensemble/points runs_stationary)")
            rc, cli_err = run_cli(d)
            if rc != 0:
                problems.append(f"{tag}: the command line exits {rc} (a skipped figure is not an error): "
                                f"{cli_err.strip()}")
    # An empty table: its figure is skipped, not drawn empty.
    with tempfile.TemporaryDirectory() as tmp:
        tables, scalars, texts = fx.sweep_tables(deltas, mus, 2)
        t = tables["ensemble/fn_by_length"]
        t.columns = [c[:0] for c in t.columns]
        d = os.path.join(tmp, "analysis")
        fx.write_analysis(d, tables, scalars, texts)
        figures, err, raised = run_in_process(d)
        if raised:
            problems.append(f"empty ensemble/fn_by_length: main raised {type(raised).__name__}: {raised}")
        if "fig3_fn_by_length.png" in figures:
            problems.append("empty ensemble/fn_by_length: fig3_fn_by_length.png written (an empty figure)")
        if "fig3_fn_by_length.png" not in err:
            problems.append(f"empty ensemble/fn_by_length: no message on stderr (stderr: {err.strip()!r})")
    return problems


def case_csv_tables():
    """Without h5py the script reads ensemble/*.csv (plain names, missing values as empty fields,
    the sidecars left aside): the same tables as results.h5."""
    import numpy as np
    problems = []
    module = fx.load_script("plot_sweep.py")
    with tempfile.TemporaryDirectory() as tmp:
        tables, scalars, texts = fx.sweep_tables([0.3, 0.5], [0.1, 0.5], 2)
        d = os.path.join(tmp, "analysis")
        fx.write_analysis(d, tables, scalars, texts)
        from_h5, _ = module.read_h5(os.path.join(d, "results.h5"))
        from_csv = module.read_csv_dir(d)
        ensemble = {n: t for n, t in from_h5.items() if n.startswith("ensemble/")}
        if sorted(from_csv) != sorted(ensemble):
            problems.append(f"CSV tables {sorted(from_csv)} differ from results.h5's {sorted(ensemble)}")
        for name in set(from_csv) & set(ensemble):
            for col, v in ensemble[name].items():
                c = from_csv[name].get(col)
                if c is None or c.shape != v.shape or not np.array_equal(c, v, equal_nan=True):
                    problems.append(f"{name}: column {col} differs between the CSV and results.h5")
        if not any(np.isnan(v).any() for t in from_csv.values() for v in t.values()):
            problems.append("the fixture has no missing value to read (an empty field)")
    return problems


CASES = {"two_delta_one_mu": case_two_delta_one_mu, "three_by_two": case_three_by_two,
         "one_delta_three_mu": case_one_delta_three_mu, "missing_tables": case_missing_tables,
         "csv_tables": case_csv_tables}


def main(argv):
    if len(argv) != 2 or argv[1] not in CASES:
        print(f"usage: {argv[0]} {{{'|'.join(CASES)}}}", file=sys.stderr)
        return 2
    problems = CASES[argv[1]]()
    for p in problems:
        print("FAIL:", p)
    print(f"{argv[1]}: {'FAILED' if problems else 'passed'} ({fx.SCRIPTS}/plot_sweep.py)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

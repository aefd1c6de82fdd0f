#!/usr/bin/env python3
"""The per-run figures of analyzer/plot.py (and plot_network.py's fabric rose) say only what is
true and are readable: loops.png makes no claim about which branch lies above (for sigma_xx the
unloading branch does) and names the branches in a legend; every axis of cycle numbers has integer
ticks only; fabric_rose.png's bars and dots are in its legend and its radial tick labels touch no
curve or dot.

    python3 tests/test_plot_run.py CASE        (CASE: one of CASES below; exit 0 pass, 1 fail)

GS_PLOT_SCRIPTS_DIR=DIR runs the checks against DIR/plot.py and DIR/plot_network.py.
"""
import contextlib
import io
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402

import plot_fixtures as fx  # noqa: E402

ORDER_CLAIM = re.compile(r"\b(above|below|over|under|higher|lower)\b", re.IGNORECASE)


def draw_run(d):
    """plot.py's main on the analysis d in this process: ({file: Figure}, stderr, exception or None)."""
    module = fx.load_script("plot.py")
    err = io.StringIO()
    raised = None
    with fx.SavedFigures() as saved, contextlib.redirect_stderr(err):
        try:
            module.main(["plot.py", d])
        except Exception as e:  # noqa: BLE001 - the failure is what the test reports
            raised = e
    return saved.figures, err.getvalue(), raised


def case_loops_and_cycle_ticks():
    problems = []
    for cycles in (14, 4, 1):
        with tempfile.TemporaryDirectory() as tmp:
            d = fx.write_run(os.path.join(tmp, "analysis"), cycles=cycles)
            figures, err, raised = draw_run(d)
            tag = f"{cycles} cycle{'s' if cycles != 1 else ''}"
            if raised:
                problems.append(f"{tag}: plot.py raised {type(raised).__name__}: {raised}")
            loops = figures.get("loops.png")
            if loops is None:
                problems.append(f"{tag}: loops.png not written")
                continue
            # The data: for sigma_xx the unloading branch lies above the loading one, for sigma_yy below.
            claims = [t for t in [loops._suptitle.get_text() if loops._suptitle else ""] + fx.all_texts(loops)
                      if ORDER_CLAIM.search(t)]
            if claims:
                problems.append(f"{tag}: loops.png claims an order of the branches: {claims}")
            legend = " | ".join(fx.legend_texts(loops))
            if not (re.search(r"(?<!un)loading", legend) and re.search(r"unloading", legend)):
                problems.append(f"{tag}: loops.png's legend does not name the loading and unloading branches "
                                f"(legend: {legend!r})")
            for name, fig in figures.items():
                problems += [f"{tag}: {p}" for p in fx.integer_tick_problems(fig, name)]
            if not fx.cycle_axes(loops):
                problems.append(f"{tag}: loops.png has no axis labelled 'cycle' (the colour bar)")
            if "convergence.png" in figures and len(fx.cycle_axes(figures["convergence.png"])) != 3:
                problems.append(f"{tag}: convergence.png: expected 3 axes labelled 'cycle'")
    return problems


def _touches(fig, ax):
    """The radial tick labels of a polar axes that touch a drawn line or dot: [(label, what)]."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    lo, hi = ax.get_ylim()
    out = []
    for text, r in zip(ax.yaxis.get_ticklabels(), ax.get_yticks()):
        if not (text.get_visible() and text.get_text() and lo <= r <= hi):
            continue
        box = text.get_window_extent(renderer)
        for line in ax.get_lines():
            xy = line.get_xydata()
            if len(xy) == 0:
                continue
            p = line.get_transform().transform(xy)
            marker = line.get_marker() not in (None, "", "None", " ")
            pad = 0.5 * (line.get_markersize() if marker else line.get_linewidth()) * fig.dpi / 72.0
            inside = ((p[:, 0] >= box.x0 - pad) & (p[:, 0] <= box.x1 + pad) &
                      (p[:, 1] >= box.y0 - pad) & (p[:, 1] <= box.y1 + pad))
            if inside.any():
                out.append((text.get_text(), line.get_label()))
    return out


def case_fabric_rose():
    problems = []
    with tempfile.TemporaryDirectory() as tmp:
        d = fx.write_run(os.path.join(tmp, "analysis"), cycles=4)
        figures, err, raised = draw_run(d)
        if raised:
            problems.append(f"plot.py raised {type(raised).__name__}: {raised}")
        fig = figures.get("fabric_rose.png")
        if fig is None:
            return problems + ["fabric_rose.png not written"]
        polar = [ax for ax in fig.axes if ax.name == "polar"]
        if len(polar) != 2:
            problems.append(f"fabric_rose.png: {len(polar)} polar panels, expected 2")
        for k, ax in enumerate(polar):
            leg = ax.get_legend()
            labels = set(t.get_text() for t in leg.get_texts()) if leg is not None else set()
            drawn = [(f"bars ({len(c)})", c.get_label()) for c in ax.containers]
            drawn += [(f"dots ({line.get_color()})" if line.get_linestyle() in ("None", "", " ") else
                       f"line ({line.get_color()})", line.get_label()) for line in fx.data_lines(ax)]
            for what, label in drawn:
                if label not in labels:
                    problems.append(f"fabric_rose.png panel {k}: the {what} are not in the legend "
                                    f"(label {label!r}; legend {sorted(labels)})")
            if not any(w.startswith("bars") for w, _ in drawn) and k == 0:
                problems.append("fabric_rose.png panel 0: no bars drawn (the 'all' class)")
            for label, what in _touches(fig, ax):
                problems.append(f"fabric_rose.png panel {k}: the radial label {label!r} touches {what!r}")
            shown = [t.get_text() for t, r in zip(ax.yaxis.get_ticklabels(), ax.get_yticks())
                     if t.get_visible() and t.get_text() and ax.get_ylim()[0] <= r <= ax.get_ylim()[1]]
            if len(shown) < 2:
                problems.append(f"fabric_rose.png panel {k}: fewer than two radial labels left ({shown})")
        if np.any([fx.NAN.search(t) for t in fx.all_texts(fig)]):
            problems.append("fabric_rose.png: 'nan' in a text")
    return problems


CASES = {"loops_and_cycle_ticks": case_loops_and_cycle_ticks, "fabric_rose": case_fabric_rose}


def main(argv):
    if len(argv) != 2 or argv[1] not in CASES:
        print(f"usage: {argv[0]} {{{'|'.join(CASES)}}}", file=sys.stderr)
        return 2
    problems = CASES[argv[1]]()
    for p in problems:
        print("FAIL:", p)
    print(f"{argv[1]}: {'FAILED' if problems else 'passed'} ({fx.SCRIPTS}/plot.py)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

"""Section IV figures of granular-analyze (paper: Petit & Medina, Sec. IV).

plot_all(results, summary, out_dir) draws, from the tables the analyzer wrote into results.h5:

  fig3_fn_by_length.png     <Fn>_l/<Fn> against l/2Rav (Fig. 3)
  fig4_networks.png         normal-force network above/below <Fn>, length network long/short (Fig. 4)
  clusters.png              clusters of the long and of the short network, largest highlighted
  fig7_fn_orientation.png   <Fn>_phi/<Fn> for long and short contacts with Eq. (2) (Fig. 7)
  fig8_ft_orientation.png   <Ft>_phi/<Fn> for long and short contacts with Eq. (3) (Fig. 8)
  force_distribution.png    P(Fn/<Fn>) of all, long, short contacts and P(|Ft|/<Fn>)
  fabric_rose.png           contact-orientation rose with 1 + a_c cos 2(phi - phi_c)

`results` is an open h5py.File or the path of results.h5; `summary` the parsed summary.json, its
path, or None (every number drawn is read from results.h5). Returns the list of files written.
Definitions: docs/ANALYSIS_SECTION4.md.
"""
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

# Colours: dark for strong / long (the load-bearing network), red for weak / short (Fig. 4).
DARK = "#1b1b1b"
RED = "#d62728"
LONG_C = "#1f4e9c"
SHORT_C = "#d62728"
ALL_C = "#444444"

plt.rcParams.update({"font.size": 11, "axes.titlesize": 12, "axes.labelsize": 12,
                     "legend.fontsize": 9.5, "figure.dpi": 100, "savefig.dpi": 150})


def _table(f, name):
    """A table of results.h5 as a dict of numpy arrays, or None when absent."""
    if name not in f:
        return None
    g = f[name]
    return {k: g[k][()] for k in g.keys() if isinstance(g[k], h5py.Dataset)}


def _scalar(f, section, name):
    """(value, error) of a scalar in results.h5 (/scalars/SECTION attributes); NaN when absent."""
    try:
        v = float(f["scalars/" + section].attrs[name])
    except KeyError:
        return float("nan"), float("nan")
    try:
        e = float(f["scalars/" + section + "/error"].attrs[name])
    except KeyError:
        e = float("nan")
    return v, e


def _pm(v, e, digits=2):
    if not np.isfinite(v):
        return "n/a"
    v = round(v, digits) + 0.0   # no "-0.0"
    if np.isfinite(e):
        return f"{v:.{digits}f} ± {e:.{digits}f}"
    return f"{v:.{digits}f}"


def _cycle_note(f):
    v, _ = _scalar(f, "run", "analysed_cycle")
    if np.isfinite(v):
        return f", peak of cycle {int(v)}"
    return ", at the peak"


def _save(fig, out_dir, name, written):
    path = os.path.join(out_dir, name)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    written.append(path)


# ----------------------------------------------------------------------------------------------
# Fig. 3

def plot_fn_by_length(f, out_dir, written):
    t = _table(f, "network/fn_by_length")
    if t is None or len(t["count"]) == 0:
        return
    ok = t["count"] > 0
    x, y, e, n = t["mean_l_over_2rav"][ok], t["fn_over_mean"][ok], t["fn_over_mean_error"][ok], t["count"][ok]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ax2 = ax.twinx()
    width = np.diff(t["l_over_2rav"][:2])[0] if len(t["l_over_2rav"]) > 1 else 0.05
    ax2.bar(t["l_over_2rav"], t["count"], width=width * 0.92, color="#bbbbbb", alpha=0.45, zorder=0)
    ax2.set_ylabel("contacts per bin", color="#777777")
    ax2.tick_params(axis="y", colors="#777777")
    ax.set_zorder(ax2.get_zorder() + 1)
    ax.patch.set_visible(False)
    colours = np.where(x > 1, LONG_C, SHORT_C)
    ax.errorbar(x, y, yerr=np.where(np.isfinite(e), e, 0), fmt="none", ecolor="#555555", lw=1, capsize=2)
    ax.scatter(x, y, c=colours, s=28 + 60 * n / n.max(), zorder=3, edgecolor="k", linewidth=0.5)
    ax.axhline(1, ls="--", color="k", lw=1)
    ax.axvline(1, ls="--", color="k", lw=1)
    ax.set_xlabel(r"$\ell / 2R_{av}$")
    ax.set_ylabel(r"$\langle F_n\rangle_\ell / \langle F_n\rangle$")
    lf, _ = _scalar(f, "network", "long_fraction")
    llf, _ = _scalar(f, "network", "long_load_fraction")
    ax.set_title(r"Fig. 3: mean normal force by branch vector length" + _cycle_note(f))
    handles = [Line2D([], [], marker="o", ls="", color=SHORT_C, mec="k", label=r"short, $\ell \leq 2R_{av}$"),
               Line2D([], [], marker="o", ls="", color=LONG_C, mec="k", label=r"long, $\ell > 2R_{av}$")]
    ax.legend(handles=handles, loc="lower center", title=f"long: {lf:.0%} of contacts, {llf:.0%} of load",
              title_fontsize=9.5)
    _save(fig, out_dir, "fig3_fn_by_length.png", written)


# ----------------------------------------------------------------------------------------------
# Fig. 4: networks drawn in the periodic box

def _segments(c, width):
    """Contact segments from x_j to x_j + branch, split where they leave [0, width) in x.

    A contact across the periodic boundary is drawn as two pieces: one from x_j to the edge, the
    other from the opposite edge to x_i. Returns (segments (M, 2, 2), index of the contact per
    segment).
    """
    xj, yj = c["x_j"], c["y_j"]
    x2, y2 = xj + c["branch_x"], yj + c["branch_y"]
    n = len(xj)
    a = np.stack([xj, yj], axis=1)
    b = np.stack([x2, y2], axis=1)
    if width <= 0:
        return np.stack([a, b], axis=1), np.arange(n)
    out = (b[:, 0] < 0) | (b[:, 0] >= width)
    inside = ~out
    segs = [np.stack([a[inside], b[inside]], axis=1)]
    idx = [np.flatnonzero(inside)]
    if out.any():
        # Cut where the segment leaves through x = 0 or x = width; the rest re-enters opposite.
        ao, bo = a[out], b[out]
        edge = np.where(bo[:, 0] >= width, width, 0.0)
        s = (edge - ao[:, 0]) / (bo[:, 0] - ao[:, 0])
        m = ao + s[:, None] * (bo - ao)
        shift = np.where(edge == width, -width, width)[:, None] * np.array([1.0, 0.0])
        segs += [np.stack([ao, m], axis=1), np.stack([m + shift, bo + shift], axis=1)]
        k = np.flatnonzero(out)
        idx += [k, k]
    return np.concatenate(segs), np.concatenate(idx)


def _draw_grains(ax, g, width):
    from matplotlib.collections import EllipseCollection

    if g is None:
        return
    x, y, r = g["x"], g["y"], g["radius"]
    # Grains near the periodic edges are drawn at both images so the picture wraps.
    xs = [x, x - width, x + width] if width > 0 else [x]
    for xx in xs:
        ec = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.c_[xx, y],
                               transOffset=ax.transData, facecolor="#f2f2f2", edgecolor="#c8c8c8",
                               linewidth=0.4, zorder=0)
        ax.add_collection(ec)


def _frame_box(ax, box):
    w, yb, yt = box["width"][0], box["y_bottom"][0], box["y_top"][0]
    ax.set_xlim(0, w)
    ax.set_ylim(yb, yt)
    ax.set_aspect("equal")
    ax.axhline(yb, color="k", lw=2)
    ax.axhline(yt, color="k", lw=2)
    for x in (0, w):
        ax.axvline(x, color="#888888", lw=0.8, ls=":")
    ax.set_xticks([])
    ax.set_yticks([])


def plot_networks(f, out_dir, written):
    c = _table(f, "network/contacts")
    box = _table(f, "network/box")
    if c is None or box is None or len(c["fn"]) == 0:
        return
    g = _table(f, "network/grains")
    w = float(box["width"][0])
    segs, idx = _segments(c, w)
    fr = c["fn_over_mean"][idx]
    strong = c["is_strong"][idx] > 0
    long_ = c["is_long"][idx] > 0
    h = box["y_top"][0] - box["y_bottom"][0]
    panel_w = 5.2
    fig, axes = plt.subplots(1, 2, figsize=(2 * panel_w + 0.6, panel_w * h / w + 1.1))
    # Line widths in points scaled to the grain size on screen: Fn = <Fn> -> about 1/6 of a mean
    # grain diameter.
    rav = float(box["mean_radius"][0])
    pts_per_m = panel_w * 72 / w
    base = max(0.3, 2 * rav * pts_per_m / 6)

    ax = axes[0]
    _draw_grains(ax, g, w)
    weak = ~strong
    ax.add_collection(LineCollection(segs[weak], colors=RED, linewidths=base * np.clip(fr[weak], 0.15, None),
                                     alpha=0.75, zorder=1, capstyle="round"))
    ax.add_collection(LineCollection(segs[strong], colors=DARK, linewidths=base * fr[strong], zorder=2,
                                     capstyle="round"))
    _frame_box(ax, box)
    sf, _ = _scalar(f, "network", "strong_fraction")
    slf, _ = _scalar(f, "network", "strong_load_fraction")
    ax.set_title("normal-force network\n" + rf"dark: $F_n > \langle F_n\rangle$ ({sf:.0%} of contacts, "
                 rf"{slf:.0%} of load)" + "\nred: below; line width $\\propto F_n$", fontsize=10.5)

    ax = axes[1]
    _draw_grains(ax, g, w)
    ax.add_collection(LineCollection(segs[~long_], colors=RED, linewidths=0.8 * base, alpha=0.85, zorder=1,
                                     capstyle="round"))
    ax.add_collection(LineCollection(segs[long_], colors=DARK, linewidths=0.8 * base, zorder=2,
                                     capstyle="round"))
    _frame_box(ax, box)
    lf, _ = _scalar(f, "network", "long_fraction")
    lsp, _ = _scalar(f, "clusters", "long_spans_y")
    ssp, _ = _scalar(f, "clusters", "short_spans_y")
    slg, _ = _scalar(f, "clusters", "short_largest_fraction_network")

    def yn(v):
        return "spans" if v == 1 else "does not span"

    ax.set_title("length network\n" + rf"dark: long $\ell > 2R_{{av}}$ ({lf:.0%}), red: short" +
                 f"\nlong {yn(lsp)} in y; short {yn(ssp)} (largest cluster {slg:.0%})", fontsize=10.5)
    fig.suptitle("Fig. 4: contact networks" + _cycle_note(f) + " (loading along y, periodic in x)", y=1.0)
    fig.tight_layout()
    _save(fig, out_dir, "fig4_networks.png", written)


def plot_clusters(f, out_dir, written):
    c = _table(f, "network/contacts")
    box = _table(f, "network/box")
    lab = _table(f, "clusters/labels")
    if c is None or box is None or lab is None or len(c["fn"]) == 0:
        return
    g = _table(f, "network/grains")
    w = float(box["width"][0])
    segs, idx = _segments(c, w)
    h = box["y_top"][0] - box["y_bottom"][0]
    panel_w = 5.2
    fig, axes = plt.subplots(1, 2, figsize=(2 * panel_w + 0.6, panel_w * h / w + 1.1))
    rav = float(box["mean_radius"][0])
    lw = max(0.5, 2 * rav * panel_w * 72 / w / 9)
    rows = c["j"].astype(int) if "j" in c else None   # grain row of each contact's j end
    cmap = plt.get_cmap("tab20")
    for ax, cls, name in ((axes[0], "long", "long contacts"), (axes[1], "short", "short contacts")):
        _draw_grains(ax, g, w)
        member = (c["is_long"] > 0) if cls == "long" else (c["is_long"] == 0)
        label = lab[cls][rows] if rows is not None else np.zeros(len(c["fn"]))
        sel = member[idx]
        lbl = label[idx][sel]
        colours = np.where(lbl[:, None] == 0, np.array(matplotlib.colors.to_rgba(DARK))[None, :],
                           cmap((lbl.astype(int) % 19 + 1) / 20.0))
        ax.add_collection(LineCollection(segs[sel], colors=colours, linewidths=np.where(lbl == 0, lw * 1.3, lw),
                                         capstyle="round"))
        _frame_box(ax, box)
        n, _ = _scalar(f, "clusters", cls + "_clusters")
        fr_net, _ = _scalar(f, "clusters", cls + "_largest_fraction_network")
        sp, _ = _scalar(f, "clusters", cls + "_spans_y")
        nul, nule = _scalar(f, "clusters", cls + "_null_largest_fraction_network")
        n = int(n) if np.isfinite(n) else 0
        ax.set_title(f"{name}: {n} cluster{'s' if n != 1 else ''}; largest (black) holds {fr_net:.0%}\n"
                     f"of the network's grains and {'spans' if sp == 1 else 'does not span'} wall to wall\n"
                     f"(shuffled labels: {nul:.0%} ± {nule:.0%})", fontsize=10.5)
    fig.suptitle("Clusters of the length networks" + _cycle_note(f), y=1.0)
    fig.tight_layout()
    _save(fig, out_dir, "clusters.png", written)


# ----------------------------------------------------------------------------------------------
# Figs. 7 and 8: orientations

def _orientation_panels(f, out_dir, written, which):
    normal = which == "n"
    fig, axes = plt.subplots(2, 1, figsize=(6.6, 7.6), sharex=True)
    any_data = False
    for ax, cls, colour, label in ((axes[0], "long", LONG_C, r"long contacts, $\ell > 2R_{av}$"),
                                   (axes[1], "short", SHORT_C, r"short contacts, $\ell \leq 2R_{av}$")):
        h = _table(f, "orientation/" + cls)
        fit = _table(f, "orientation/" + cls + "_fit")
        if h is None:
            continue
        any_data = True
        ok = h["count"] > 0
        y = h["fn_over_mean" if normal else "ft_over_mean"]
        e = h["fn_over_mean_error" if normal else "ft_over_mean_error"]
        width = 180.0 / len(h["phi_deg"])
        ax.bar(h["phi_deg"][ok], y[ok], width=width * 0.9, color=colour, alpha=0.35, edgecolor=colour,
               label=label + f" ({int(h['count'].sum())})")
        ax.errorbar(h["phi_deg"][ok], y[ok], yerr=np.where(np.isfinite(e[ok]), e[ok], 0), fmt="o", ms=3.5,
                    color=colour, capsize=2, lw=1)
        if fit is not None:
            s = "orientation"
            if normal:
                m, me = _scalar(f, s, cls + "_m_n")
                a, ae = _scalar(f, s, cls + "_a_n")
                p, pe = _scalar(f, s, cls + "_p_n")
                ph, phe = _scalar(f, s, cls + "_phi_n")
                a2, a2e = _scalar(f, s, cls + "_a_n_p2")
                lab_free = (f"Eq. (2): $m_n$={_pm(m, me)}, $a_n$={_pm(a, ae)},\n"
                            f"$p_n$={_pm(p, pe)}, $\\phi_n$={_pm(ph, phe, 1)}°")
                lab_two = f"$p_n$ = 2 held: $a_n$={_pm(a2, a2e)}"
                ax.plot(fit["phi_deg"], fit["fn_fit"], color="k", lw=1.8, label=lab_free)
                ax.plot(fit["phi_deg"], fit["fn_fit_p2"], color="k", lw=1.2, ls="--", label=lab_two)
                ax.axhline(1, color="#777777", lw=0.8, ls=":")
            else:
                a, ae = _scalar(f, s, cls + "_a_t")
                p, pe = _scalar(f, s, cls + "_p_t")
                ph, phe = _scalar(f, s, cls + "_phi_t")
                a2, a2e = _scalar(f, s, cls + "_a_t_p2")
                lab_free = f"Eq. (3): $a_t$={_pm(a, ae)}, $p_t$={_pm(p, pe)},\n$\\phi_t$={_pm(ph, phe, 1)}°"
                lab_two = f"$p_t$ = 2 held: $a_t$={_pm(a2, a2e)}"
                ax.plot(fit["phi_deg"], fit["ft_fit"], color="k", lw=1.8, label=lab_free)
                ax.plot(fit["phi_deg"], fit["ft_fit_p2"], color="k", lw=1.2, ls="--", label=lab_two)
                ax.axhline(0, color="#777777", lw=0.8)
        ax.set_ylabel(r"$\langle F_n\rangle_\phi / \langle F_n\rangle$" if normal
                      else r"$\langle F_t\rangle_\phi / \langle F_n\rangle$")
        # Room above the data for the legend, so it never hides a bin.
        lo, hi = ax.get_ylim()
        if normal:
            lo = min(0.0, lo)
        ax.set_ylim(lo, hi + 0.55 * (hi - lo))
        ax.legend(loc="upper center", framealpha=0.9, ncol=1)
        ax.grid(alpha=0.3)
    if not any_data:
        plt.close(fig)
        return
    axes[1].set_xlim(-90, 90)
    axes[1].set_xticks(np.arange(-90, 91, 30))
    axes[1].set_xlabel(r"contact angle $\phi$ from the loading axis $y$ [deg]")
    if normal:
        fig.suptitle("Fig. 7: normal force by contact orientation" + _cycle_note(f), y=0.995)
        name = "fig7_fn_orientation.png"
    else:
        fig.suptitle("Fig. 8: tangential force by contact orientation" + _cycle_note(f), y=0.995)
        name = "fig8_ft_orientation.png"
    fig.tight_layout()
    _save(fig, out_dir, name, written)


# ----------------------------------------------------------------------------------------------
# Beyond the paper: force distributions and fabric

def plot_force_distribution(f, out_dir, written):
    d = _table(f, "forces/distribution")
    if d is None or len(d["f"]) == 0:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    x = d["f"]
    for key, colour, label, style in (("p_fn", ALL_C, r"$F_n$, all contacts", "-o"),
                                      ("p_fn_long", LONG_C, r"$F_n$, long", "-s"),
                                      ("p_fn_short", SHORT_C, r"$F_n$, short", "-^"),
                                      ("p_ft", "#2ca02c", r"$|F_t|$, all contacts", "--")):
        y = d[key]
        ok = y > 0
        ax.semilogy(x[ok], y[ok], style, color=colour, ms=3.5, lw=1.2, label=label)
    beta, be = _scalar(f, "forces", "tail_beta")
    if np.isfinite(beta):
        # The fitted tail through the mean of ln P over f > 1 (same bins as the fit).
        ok = (x > 1) & (d["count_fn"] >= 5)
        if ok.any():
            c0 = np.mean(np.log(d["p_fn"][ok]) + beta * x[ok])
            xx = np.linspace(1, x.max(), 50)
            ax.semilogy(xx, np.exp(c0 - beta * xx), color="k", lw=1, ls=":",
                        label=rf"tail $\propto e^{{-\beta f}}$, $\beta$ = {_pm(beta, be)}")
    ax.axvline(1, color="#777777", lw=0.8, ls=":")
    ax.set_xlabel(r"$f = F / \langle F_n\rangle$")
    ax.set_ylabel(r"probability density $P(f)$")
    ax.set_title("Force distributions" + _cycle_note(f))
    ax.legend()
    ax.grid(alpha=0.3, which="both")
    _save(fig, out_dir, "force_distribution.png", written)


def _place_radial_labels(fig, ax, step_deg=5.0):
    """Puts the radial tick labels on the ray where they touch the fewest drawn curves and dots
    (the most clearance on a tie), and blanks a label that still touches one. Geometry in display
    pixels, from the labels' rendered extents and every vertex of the axes' lines."""
    fig.canvas.draw()   # the label offsets are only final after a first draw
    renderer = fig.canvas.get_renderer()
    pts, pads = [], []
    for line in ax.get_lines():
        xy = line.get_xydata()
        if len(xy) == 0:
            continue
        marker = line.get_marker() not in (None, "", "None", " ")
        size = line.get_markersize() if marker else line.get_linewidth()
        pts.append(line.get_transform().transform(xy))
        pads.append(np.full(len(xy), 0.5 * size * fig.dpi / 72.0 + 1.0))
    if not pts:
        return
    pts, pads = np.concatenate(pts), np.concatenate(pads)

    def touching(label):
        b = label.get_window_extent(renderer)
        dx = np.maximum(np.maximum(b.x0 - pts[:, 0], pts[:, 0] - b.x1), 0)
        dy = np.maximum(np.maximum(b.y0 - pts[:, 1], pts[:, 1] - b.y1), 0)
        gap = np.hypot(dx, dy) - pads
        return gap.min()

    def labels():
        ax.yaxis.get_tightbbox(renderer)   # places the tick labels for the current ray
        lo, hi = ax.get_ylim()
        return [(t, r) for t, r in zip(ax.yaxis.get_ticklabels(), ax.get_yticks())
                if lo <= r <= hi and t.get_visible() and t.get_text()]

    best = None
    for angle in np.arange(0.0, 360.0, step_deg):
        ax.set_rlabel_position(angle)
        gaps = [touching(t) for t, _ in labels()]
        if not gaps:
            return
        score = (sum(g <= 0 for g in gaps), -min(gaps))
        if best is None or score < best[0]:
            best = (score, angle)
    ax.set_rlabel_position(best[1])
    placed = labels()
    ticks = [r for _, r in placed]
    ax.set_yticks(ticks)
    ax.set_yticklabels([t.get_text() if touching(t) > 0 else "" for t, _ in placed])


def plot_fabric(f, out_dir, written):
    r = _table(f, "fabric/rose")
    t = _table(f, "fabric/tensor")
    if r is None or t is None:
        return
    fig, axes = plt.subplots(1, 2, figsize=(11.5, 6.9), subplot_kw={"projection": "polar"})
    phi = np.deg2rad(r["phi_deg"])
    width = np.pi / len(phi)
    bin_deg = 180.0 / len(phi)
    grid = np.linspace(-np.pi, np.pi, 721)
    # Class rows of fabric/tensor: 0 all, 1 long, 2 short, 3 strong, 4 weak.
    panels = ((axes[0], "by branch vector length", ((0, "all", ALL_C), (1, "long", LONG_C), (2, "short", SHORT_C))),
              (axes[1], "by normal force", ((3, "strong", DARK), (4, "weak", RED))))
    for ax, title, classes in panels:
        ax.set_theta_zero_location("N")   # phi = 0 along the loading axis y (up)
        ax.set_theta_direction(-1)        # phi grows towards +x (clockwise on the page)
        data, fits = [], []
        top = 0.0
        for k, cls, colour in classes:
            key = "density_" + cls
            if key not in r:
                continue
            # A contact line at phi is also the line at phi + 180 deg: draw both halves.
            th, dd = np.r_[phi, phi + np.pi], np.r_[r[key], r[key]]
            top = max(top, np.nanmax(dd))
            what = f"{cls}: density per {bin_deg:g}° bin" + (" (bars)" if cls == "all" else " (dots)")
            if cls == "all":
                data.append(ax.bar(th, dd, width=width * 0.95, color=colour, alpha=0.22, edgecolor=colour, lw=0.6,
                                   label=what))
            else:
                data += ax.plot(th, dd, "o", color=colour, ms=3.5, label=what)
            rows = np.flatnonzero(t["class"] == k)
            if len(rows):
                a_c, pc = t["a_c"][rows[0]], np.deg2rad(t["phi_c_deg"][rows[0]])
                curve = 1 + a_c * np.cos(2 * (grid - pc))
                top = max(top, np.nanmax(curve))
                fits += ax.plot(grid, curve, color=colour, lw=1.7,
                                label=f"{cls}: $a_c$ = {a_c:.3f}, $\\phi_c$ = {np.rad2deg(pc):.0f}° (line)")
        if top > 0:
            ax.set_ylim(0, 1.08 * top)
        ax.set_xticks(np.deg2rad(np.arange(0, 360, 45)))
        ax.set_xticklabels(["0° (y)", "45°", "90° (x)", "135°", "180°", "225°", "270°", "315°"])
        ax.set_title(title, pad=18)
        # Two columns: the binned densities (bars, dots), then the fitted lines.
        ax.legend(handles=data + fits, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=2, fontsize=8.5)
    fig.suptitle("Contact fabric: orientation density per class (1 = isotropic); lines "
                 r"$1 + a_c \cos 2(\phi - \phi_c)$ from $\langle n\,n\rangle$" + _cycle_note(f), y=1.05)
    fig.tight_layout()
    for ax, _, _ in panels:
        _place_radial_labels(fig, ax)
    _save(fig, out_dir, "fabric_rose.png", written)


# ----------------------------------------------------------------------------------------------

def plot_all(results, summary=None, out_dir="."):
    """Draws every Section IV figure into out_dir; returns the paths written."""
    del summary  # every number comes from results.h5 (its /scalars mirror summary.json)
    os.makedirs(out_dir, exist_ok=True)
    own = not isinstance(results, h5py.File)
    f = h5py.File(results, "r") if own else results
    written = []
    try:
        for draw in (plot_fn_by_length, plot_networks, plot_clusters, plot_force_distribution, plot_fabric):
            draw(f, out_dir, written)
        _orientation_panels(f, out_dir, written, "n")
        _orientation_panels(f, out_dir, written, "t")
    finally:
        if own:
            f.close()
    return written


if __name__ == "__main__":
    import sys

    if len(sys.argv) != 3:
        print("usage: plot_network.py RESULTS.h5 OUT_DIR", file=sys.stderr)
        sys.exit(1)
    for p in plot_all(sys.argv[1], None, sys.argv[2]):
        print(p)

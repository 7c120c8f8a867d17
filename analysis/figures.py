# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The paper's figures and the ones beyond it, each drawn from a table of plotted rows (the CSV
written beside the picture, so that a figure is redrawn from its CSV without running anything):
contour maps of the overall flow (Figs. 2-4), velocity profiles v(z) (Figs. 5, 6), a snapshot
of grains on the base with the level flows as arrows (Fig. 1), the flow against Gamma and the
control bases. Every axis names its unit (docs/model.md: lengths in grain diameters sigma,
times in tau), every caption says what its error bars are (error_note: the replicas' combined
error, or one run's, which no replica has checked), a point that failed, was flagged (an error
that is a lower bound, replicas that disagree, a cap reached) or ran at a smaller dt has a marker
of its own, and a map too sparse to contour says so."""

import csv
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from analysis.precision import CONTOUR_INTERVAL, STILL  # noqa: E402

DPI = 150

# The quantities of the tables: the unit a CSV header gives in parentheses, "NAME (UNIT)"
# (columns without one are words or counts of their own), and the axis label of each.
UNITS = {
    "f": "1/tau",
    "s": "teeth",
    "h": "layers",
    "Gamma": "dimensionless",
    "flow": "sigma/tau",
    "err": "sigma/tau",
    "z": "sigma",
    "v": "sigma/tau",
    "count": "grains",
    "x": "sigma",
    "y": "sigma",
    "radius": "sigma",
    "dt_used": "tau",
    "dt": "tau",
    "base_phase": "cycles",
    "difference": "sigma/tau",
    "difference_err": "sigma/tau",
    "wall_time": "s",
    "cpu_time": "s",
    "tau": "cycles",
    "start": "cycles",
    "cycles_needed": "cycles",
    "needed_for": "sigma/tau",
    "phase": "cycles",
    "density": "1/sigma^2",
    "samples": "grain-steps",
    "vx": "sigma/tau",
    "vy": "sigma/tau",
    "stress": "m/tau^2",
    "stress_err": "m/tau^2",
    "plane_z": "sigma",
    "contact": "m/tau^2",
    "contact_err": "m/tau^2",
    "transfer": "m/tau^2",
    "transfer_err": "m/tau^2",
    "base_above": "m/tau^2",
    "gap": "sigma",
    "mu_w": "dimensionless",
}
LABELS = {
    "f": "f (1/τ)",
    "s": "s (teeth)",
    "h": "h (grain layers)",
    "Gamma": "Γ = A (2π f)² / g (dimensionless)",
    "flow": "overall flow (σ/τ)",
    "z": "z, height above the valleys (σ)",
    "v": "v, level flow (σ/τ)",
    "x": "x (σ)",
    "y": "y (σ)",
    "gap": "gap D of the cell: wall to wall, or the period in depth (σ)",
}
TEXT_COLUMNS = {"status", "flag", "retry", "label", "base", "mirror", "engine", "message"}
TEXT_COLUMNS |= {"error_from", "converged", "stopped_by", "reason", "point", "estimate"}
TEXT_COLUMNS |= {"height", "title", "part"}
# The markers of points that are not plain good ones, the same in every figure.
FAILED = dict(marker="X", color="tab:red", ls="none", ms=7)
FLAGGED = dict(marker="o", mfc="none", mec="k", ls="none", ms=7)
RETRIED = dict(marker="^", mfc="none", mec="tab:purple", ls="none", ms=7)


def error_note(rows) -> str:
    """What the error bars of a figure of these rows are (their column error_from): the
    combination of R replicas (their per-cycle series reblocked, their scatter checked), one
    run's reblocked error (no replica has checked it: a lower bound where the layer's memory is as
    long as the run), or one run's block error (an engine without the per-cycle series, or a
    table from before the column); and what an open circle means."""
    ok = [r for r in rows if _status(r) == "ok"]
    kinds = {r.get("error_from") or "blocks of one run" for r in ok}
    reps = sorted({int(r["replicas"]) for r in ok if r.get("replicas")})
    open_circle = "open circles: not converged (a lower bound), replicas disagree or cap reached"
    if kinds == {"replicas"}:
        n = f"{reps[0]}" if len(reps) == 1 else f"{reps[0]}-{reps[-1]}"
        return f"error bars: ±1 standard error of {n} replicas combined;\n{open_circle}"
    if kinds == {"one run"}:
        return (
            "error bars: ±1 standard error of one run (unchecked by replicas: a lower bound\n"
            f"where the layer's memory is long);\n{open_circle}"
        )
    if kinds <= {"blocks of one run"}:
        n = _blocks(rows)
        n = f"{n:g} " if n else ""
        return f"error bars: ±1 standard error of the {n}block means of one run"
    return f"error bars: ±1 standard error of the kind each point's error_from says;\n{open_circle}"


# ---------------------------------------------------------------------------------------------
# Tables


def header(name: str) -> str:
    """The CSV header of a column: NAME (UNIT) where it has a unit."""
    return f"{name} ({UNITS[name]})" if name in UNITS else name


def write_table(path, rows, columns):
    """The plotted rows as a CSV with unit headers, full-precision numbers, '' for None."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow([header(c) for c in columns])
        for r in rows:
            w.writerow(["" if r.get(c) is None else _cell(r.get(c)) for c in columns])


def _cell(x):
    """A number at full precision (whole numbers without a decimal point), or the text."""
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return str(int(x)) if x.is_integer() and abs(x) < 1e15 else repr(x)
    return str(x)


def read_table(path) -> list:
    """The rows of a CSV write_table wrote, keyed by column name (its header without the unit);
    numbers as floats, empty cells as None."""
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        names = [h.split(" (", 1)[0] for h in next(reader)]
        rows = []
        for cells in reader:
            row = {}
            for name, cell in zip(names, cells):
                if cell == "":
                    row[name] = "" if name in TEXT_COLUMNS else None
                elif name in TEXT_COLUMNS:
                    row[name] = cell
                else:
                    row[name] = float(cell)
            rows.append(row)
    return rows


def save(fig, path):
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return Path(path)


def _blocks(rows):
    done = {r.get("blocks") for r in rows if r.get("blocks")}
    return done.pop() if len(done) == 1 else None


def _status(r):
    return r.get("status") or "ok"


def _legend(ax, handles, **kw):
    if handles:
        ax.legend(handles=handles, fontsize=7, **kw)


def _special_handles(rows):
    """Legend entries for the kinds of special points present among rows."""
    handles = []
    if any(_status(r) == "failed" for r in rows):
        handles.append(Line2D([], [], label="failed (results.csv: error)", **FAILED))
    if any(_status(r) == "pending" for r in rows):
        handles.append(Line2D([], [], marker="+", color="0.3", ls="none", label="not run"))
    if any(r.get("flag") for r in rows):
        handles.append(Line2D([], [], label="flagged: error doubtful (CSV column flag)", **FLAGGED))
    if any(r.get("retry") for r in rows):
        handles.append(Line2D([], [], label="run at a smaller dt (column retry)", **RETRIED))
    return handles


# ---------------------------------------------------------------------------------------------
# Maps


def grid(rows, x, y, value="flow"):
    """Rows on a rectangular (x, y) grid -> sorted axes and the value matrix (NaN where a point
    has no value)."""
    xs = sorted({float(r[x]) for r in rows})
    ys = sorted({float(r[y]) for r in rows})
    z = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        if r.get(value) is not None and _status(r) == "ok":
            z[ys.index(float(r[y])), xs.index(float(r[x]))] = float(r[value])
    return np.array(xs), np.array(ys), z


def contour_levels(z, interval=CONTOUR_INTERVAL):
    """The multiples of the interval that span the finite values of z."""
    lo = np.floor(np.nanmin(z) / interval)
    hi = np.ceil(np.nanmax(z) / interval)
    return np.arange(lo, hi + 1) * interval


def too_few(z) -> str:
    """Why a map of z cannot be contoured ('' when it can): contours need values on at least
    two columns and two rows of the grid, four in all."""
    finite = np.isfinite(z)
    rows, cols = finite.any(axis=1).sum(), finite.any(axis=0).sum()
    if finite.sum() >= 4 and rows >= 2 and cols >= 2:
        return ""
    return (
        f"too few points with a flow for contours: {finite.sum()} "
        f"(on {cols} x {rows} grid values; a map needs 4, on 2 x 2)"
    )


def contour_figure(rows, x, y, title, interval=CONTOUR_INTERVAL):
    """The overall flow on an (x, y) grid: filled contours every `interval` with a colour bar,
    labelled contour lines (positive solid, negative dashed, zero thick), the sampled points
    marked (no flow: the layer stays on the base; failed, flagged, retried points each their
    own marker); a grid too sparse for contours says so in the map."""
    xs, ys, z = grid(rows, x, y)
    still = np.abs(z) < STILL  # below take-off the flow is zero to round-off: no contours there
    z_plot = np.where(still, np.nan, z)
    fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    why = too_few(z_plot)
    if not why:
        levels = contour_levels(z_plot, interval)
        top = np.abs(levels).max()  # a norm symmetric about 0: white is no flow
        filled = ax.contourf(
            xs, ys, z_plot, levels=levels, cmap="RdBu_r", vmin=-top, vmax=top, alpha=0.55
        )
        bar = fig.colorbar(
            filled, ax=ax, label=LABELS["flow"], shrink=0.9, ticks=MaxNLocator(8, symmetric=False)
        )
        bar.ax.tick_params(labelsize=7)
        lines = [l for l in levels if abs(l) > 1e-12]
        cs = ax.contour(
            xs,
            ys,
            z_plot,
            levels=lines,
            colors="k",
            linewidths=0.7,
            linestyles=["dashed" if l < 0 else "solid" for l in lines],
        )
        # about six labelled levels, each a multiple of the labelled step
        step = max(2, math.ceil(len(lines) / 6))
        labelled = [l for l in lines if round(l / interval) % step == 0]
        ax.clabel(cs, labelled, fmt=lambda v: f"{v:+.3f}", fontsize=6, inline_spacing=2)
        if np.nanmin(z_plot) < 0 < np.nanmax(z_plot):
            ax.contour(xs, ys, z_plot, levels=[0.0], colors="k", linewidths=2.2)
    else:
        ax.text(
            0.5, 0.5, why, transform=ax.transAxes, ha="center", va="center", fontsize=8, wrap=True
        )
    _mark_points(ax, rows, x, y, still, xs, ys)
    for values, limits in ((xs, ax.set_xlim), (ys, ax.set_ylim)):
        if len(values) > 1:  # a margin, so that the points on the edges show whole
            pad = 0.03 * (values.max() - values.min())
            limits(values.min() - pad, values.max() + pad)
    ax.set_xlabel(LABELS[x])
    ax.set_ylabel(LABELS[y])
    ax.set_title(
        f"{title}\ncontours every {interval:g} σ/τ: solid > 0, dashed < 0, thick = 0\n"
        f"{map_error_note(rows)}",
        fontsize=9,
    )
    return fig


def map_error_note(rows) -> str:
    """What a map says of its values' errors: a map draws no error bars, its CSV holds each
    point's (err), of the kind error_note names."""
    note = error_note(rows).split(";")[0].removeprefix("error bars: ±1 standard error of ")
    return f"no error bars on a map; each point's err (its CSV) is that of\n{note}"


def _mark_points(ax, rows, x, y, still, xs, ys):
    """The sampled points of a map, each kind with its marker, and their legend."""
    plain, calm = [], []
    for r in rows:
        px, py = float(r[x]), float(r[y])
        status = _status(r)
        if status == "failed":
            ax.plot(px, py, **FAILED)
        elif status == "pending":
            ax.plot(px, py, marker="+", color="0.3", ls="none")
        elif still[list(ys).index(py), list(xs).index(px)]:
            calm.append((px, py))
        else:
            plain.append((px, py))
        if status == "ok" and r.get("flag"):
            ax.plot(px, py, **FLAGGED)
        if status == "ok" and r.get("retry"):
            ax.plot(px, py, **RETRIED)
    if plain:
        ax.plot(*zip(*plain), ".", color="0.35", ms=2.5)
    handles = _special_handles(rows)
    if calm:
        ax.plot(*zip(*calm), "x", color="0.3", ms=4)
        handles.append(
            Line2D(
                [], [], marker="x", color="0.3", ls="none", label="no flow: the layer stays down"
            )
        )
    _legend(ax, handles, loc="lower left", framealpha=0.85)


# ---------------------------------------------------------------------------------------------
# Curves and bars


def gamma(f, g, amplitude):
    """Gamma = A (2 pi f)^2 / g, the base's peak acceleration in units of gravity."""
    return amplitude * (2 * math.pi * float(f)) ** 2 / g


def flow_vs_gamma_figure(rows, title):
    """rows: s, Gamma, flow, err (status, flag): the flow against Gamma, one curve per s, with
    block error bars; failed points on the zero line with their own marker."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    for k, s in enumerate(sorted({r["s"] for r in rows})):
        mine = sorted((r for r in rows if r["s"] == s), key=lambda r: r["Gamma"])
        good = [r for r in mine if _status(r) == "ok"]
        colour = f"C{k}"
        ax.errorbar(
            [r["Gamma"] for r in good],
            [r["flow"] for r in good],
            [_err(r) for r in good],
            marker="o",
            ms=3,
            capsize=2,
            color=colour,
            label=f"s = {s:g}",
        )
        for r in good:
            if r.get("flag"):
                ax.plot(r["Gamma"], r["flow"], **FLAGGED)
            if r.get("retry"):
                ax.plot(r["Gamma"], r["flow"], **RETRIED)
        bad = [r for r in mine if _status(r) == "failed"]
        if bad:
            ax.plot([r["Gamma"] for r in bad], [0.0] * len(bad), **FAILED)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axvline(1.0, color="0.5", lw=0.6, ls=":")
    ax.text(1.02, 0.97, "take-off, Γ = 1", transform=ax.get_xaxis_transform(), fontsize=7, va="top")
    ax.set_xlabel(LABELS["Gamma"])
    ax.set_ylabel(LABELS["flow"])
    ax.set_title(f"{title}\n{error_note(rows)}", fontsize=9)
    handles = ax.get_legend_handles_labels()[0] + _special_handles(rows)
    _legend(ax, handles)
    return fig


def _err(r):
    e = r.get("err")
    return np.nan if e is None else e


def controls_figure(rows, title):
    """rows: label, flow, err (status, flag): one horizontal bar per base, with its block error;
    a failed base an empty hatched bar marked 'failed', a flagged one an open bar."""
    fig, ax = plt.subplots(figsize=(6.4, 0.5 * len(rows) + 1.8), layout="constrained")
    colours = ["tab:orange", "tab:purple", "tab:gray", "tab:green"]
    y = np.arange(len(rows))[::-1]
    for k, (r, yk) in enumerate(zip(rows, y)):
        colour = colours[(k // 2) % len(colours)]
        if _status(r) != "ok":
            ax.barh(yk, 0.0, height=0.6)
            ax.plot(0.0, yk, **FAILED)
            ax.text(0.0, yk + 0.32, "  failed", va="bottom", fontsize=7, color="tab:red")
            continue
        open_bar = bool(r.get("flag"))
        ax.barh(
            yk,
            r["flow"],
            xerr=_err(r),
            height=0.6,
            capsize=4,
            color="none" if open_bar else colour,
            edgecolor=colour,
            lw=1.2,
        )
    ax.set_yticks(y, [r["label"] for r in rows], fontsize=8)
    ax.axvline(0.0, color="k", lw=0.6)
    ax.set_xlabel(LABELS["flow"])
    ax.set_title(f"{title}\n{error_note(rows)}", fontsize=9, wrap=True)
    _legend(ax, _special_handles(rows), loc="lower right")
    return fig


# ---------------------------------------------------------------------------------------------
# Profiles and the snapshot


def profiles_figure(rows, title):
    """rows: f, s, z, v, err (status, flag): v(z) with block error bars, one curve per s and one
    panel per f on a shared v axis; a failed point is named in its panel's legend with the failed
    marker, a flagged one drawn with open markers."""
    fs = sorted({r["f"] for r in rows if r.get("f") is not None}) or [None]
    fig, axes = plt.subplots(
        1,
        len(fs),
        figsize=(max(6.4, 4.6 * len(fs) + 0.8), 4.6),
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    for ax, f in zip(axes[0], fs):
        mine = [r for r in rows if r.get("f") == f]
        handles = []
        for k, s in enumerate(sorted({r["s"] for r in mine})):
            curve = [
                r for r in mine if r["s"] == s and _status(r) == "ok" and r.get("z") is not None
            ]
            if curve:
                curve.sort(key=lambda r: r["z"])
                flagged = any(r.get("flag") for r in curve)
                line = ax.errorbar(
                    [r["z"] for r in curve],
                    [r["v"] for r in curve],
                    [_err(r) for r in curve],
                    marker="o",
                    ms=3.5 if flagged else 3,
                    mfc="none" if flagged else None,
                    capsize=2,
                    color=f"C{k}",
                    label=f"s = {s:g}" + (" (flagged)" if flagged else ""),
                )
                handles.append(line)
            if any(r["s"] == s and _status(r) == "failed" for r in mine):
                handles.append(Line2D([], [], label=f"s = {s:g}: failed, no profile", **FAILED))
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel(LABELS["z"])
        if f is not None:
            ax.set_title(f"f = {f:g}/τ", fontsize=9)
        _legend(ax, handles, loc="lower left")
    axes[0][0].set_ylabel(LABELS["v"])
    fig.suptitle(f"{title}\n{error_note(rows)}", fontsize=10)
    return fig


def nice_key(largest) -> float:
    """A round flow for the arrow-scale key: 1, 2 or 5 times a power of ten, at most the
    largest flow drawn (0.1 where nothing flows)."""
    if not largest > 0:
        return 0.1
    power = 10 ** math.floor(math.log10(largest))
    return max(k * power for k in (1, 2, 5) if k * power <= largest * (1 + 1e-12))


def arrows(ax, flows, x0, scale, y_shift=0.0, key_y=None):
    """One arrow per level (z, v) from x0, of length scale x v (blue to +x, red to -x), and the
    key: an arrow of a round flow with its value in sigma/tau."""
    for z, v in flows:
        ax.annotate(
            "",
            xy=(x0 + scale * v, z + y_shift),
            xytext=(x0, z + y_shift),
            arrowprops=dict(arrowstyle="->", color="tab:blue" if v > 0 else "tab:red", lw=1.5),
        )
    key = nice_key(max([abs(v) for _, v in flows], default=0.0))
    top = key_y if key_y is not None else max([z for z, _ in flows], default=0.0) + 1.5
    ax.annotate(
        "", xy=(x0 + scale * key, top), xytext=(x0, top), arrowprops=dict(arrowstyle="->", lw=1.2)
    )
    ax.text(x0, top + 0.35, f"key: {key:g} σ/τ", fontsize=7, va="bottom")
    return key


def draw_scene(ax, grains, base, base_d, face_grains="#d9a441"):
    """Grains (x, y, radius, and a colour each or one for all) and base disks (x, y) as disks."""
    ax.add_collection(
        PatchCollection(
            [Circle((x, y), base_d / 2) for x, y in base], facecolor="#555555", edgecolor="none"
        )
    )
    ax.add_collection(
        PatchCollection(
            [Circle((x, y), r) for x, y, r in zip(grains["x"], grains["y"], grains["radius"])],
            facecolor=face_grains,
            edgecolor="k",
            lw=0.2,
        )
    )


def snapshot_figure(levels, grains, base, base_d, title, x_range=(0.0, 30.0)):
    """Grains and base disks in the window x_range, and to its right one arrow per level (rows
    with z, v) with an arrow-scale key. grains: x, y, radius arrays; base: (x, y) centres."""
    lo, hi = x_range
    inside = (grains["x"] >= lo - 1) & (grains["x"] <= hi + 1)
    shown = {k: np.asarray(v)[inside] for k, v in grains.items()}
    flows = [(r["z"], r["v"]) for r in levels]
    reach = 0.2 * (hi - lo)
    scale = reach / max([abs(v) for _, v in flows] + [0.05])
    x_arrow = hi + 1.0 + reach
    top = max([float(np.max(shown["y"])) + 0.5 if len(shown["y"]) else 0.0] + [z for z, _ in flows])
    key_y = top + 1.0
    width = x_arrow + reach + 0.5 - lo
    height = key_y + 1.5
    fig, ax = plt.subplots(figsize=(10, 10 * (height + 0.6) / width + 1.2), layout="constrained")
    near = (base[:, 0] >= lo - 1) & (base[:, 0] <= hi + 1)
    draw_scene(ax, shown, base[near], base_d)
    arrows(ax, flows, x_arrow, scale, key_y=key_y)
    ax.axvline(hi + 0.5, color="0.7", lw=0.5)
    ax.set_xlim(lo, x_arrow + reach + 0.5)
    ax.set_ylim(-0.6, height)
    ax.set_aspect("equal")
    ax.set_xlabel(LABELS["x"])
    ax.set_ylabel(LABELS["y"])
    ax.set_title(title, fontsize=9)
    return fig

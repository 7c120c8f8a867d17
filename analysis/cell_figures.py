# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The figures of the quasi-2D cell (docs/cell.md), each drawn from the plotted rows of several
sweeps (their column part: the cell with walls, the cell periodic in depth, the 2D layer): the
overall flow against a grid variable per part, the flow against the cell's gap per wall friction
beside the periodic cell and the 2D layer, and the profiles v(z) against the gap. The markers,
units and error notes are those of analysis/figures.py."""

import matplotlib.pyplot as plt
import numpy as np

from analysis.figures import FAILED, FLAGGED, LABELS, _err, _legend, _special_handles, _status
from analysis.figures import error_note

WALLS, PERIODIC, PLANE = "walls", "periodic in depth", "2D layer"


def _good(rows):
    return [r for r in rows if _status(r) == "ok" and r.get("flow") is not None]


def _curve(ax, rows, x, label, colour, **style):
    """One errorbar curve of the flow against x through the good rows (sorted along x), open
    markers on the flagged ones; failed rows on the zero line with the failed marker."""
    good = sorted(_good(rows), key=lambda r: r[x])
    if good:
        ax.errorbar(
            [r[x] for r in good],
            [r["flow"] for r in good],
            [_err(r) for r in good],
            capsize=2,
            color=colour,
            label=label,
            **{"marker": "o", "ms": 4, **style},
        )
        for r in good:
            if r.get("flag"):
                ax.plot(r[x], r["flow"], **FLAGGED)
    bad = [r for r in rows if _status(r) == "failed" and r.get(x) is not None]
    if bad:
        ax.plot([r[x] for r in bad], [0.0] * len(bad), **FAILED)


def curves_figure(rows, x, title):
    """rows: part, x, flow, err (status, flag): the overall flow against x, one curve per part."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    for k, part in enumerate(dict.fromkeys(r["part"] for r in rows)):
        _curve(ax, [r for r in rows if r["part"] == part], x, part, f"C{k}")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel(LABELS.get(x, x))
    ax.set_ylabel(LABELS["flow"])
    ax.set_title(f"{title}\n{error_note(rows)}", fontsize=9)
    _legend(ax, ax.get_legend_handles_labels()[0] + _special_handles(rows))
    return fig


def _band(ax, rows, label, colour):
    """The 2D layer's flow as a horizontal line and its error as a band across the panel."""
    good = _good(rows)
    if not good:
        return
    v, e = good[0]["flow"], _err(good[0])
    ax.axhline(v, color=colour, lw=1.2, ls="--", label=label)
    if np.isfinite(e):
        ax.axhspan(v - e, v + e, color=colour, alpha=0.15, lw=0)


def gap_figure(rows, title):
    """rows: part, s, gap, mu_w, flow, err (status, flag): one panel per s; the cell with walls
    as the flow against the gap, one curve per wall friction mu_w; the cell periodic in depth a
    diamond at its period; the 2D layer a dashed line with its error band."""
    ss = sorted({r["s"] for r in rows if r.get("s") is not None})
    fig, axes = plt.subplots(
        1, len(ss), figsize=(4.4 * len(ss) + 1.2, 4.4), squeeze=False, layout="constrained"
    )
    for ax, s in zip(axes[0], ss):
        mine = [r for r in rows if r.get("s") == s]
        walls = [r for r in mine if r["part"] == WALLS]
        for k, mu_w in enumerate(sorted({r["mu_w"] for r in walls})):
            label = f"walls, μ_w = {mu_w:g}" + (" (frictionless)" if mu_w == 0 else "")
            _curve(ax, [r for r in walls if r["mu_w"] == mu_w], "gap", label, f"C{k}")
        periodic = [r for r in mine if r["part"] == PERIODIC]
        for r in periodic:
            r_label = f"periodic in depth, period {r['gap']:g}"
            _curve(ax, [r], "gap", r_label, "k", marker="D", ms=6, ls="none")
        _band(ax, [r for r in mine if r["part"] == PLANE], "2D layer (disks)", "0.35")
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel(LABELS["gap"])
        ax.set_ylabel(LABELS["flow"])
        ax.set_title(f"s = {s:g} teeth", fontsize=9)
        last = ax is axes[0][-1]
        _legend(ax, ax.get_legend_handles_labels()[0] + (_special_handles(rows) if last else []))
    fig.suptitle(f"{title}\n{error_note(rows)}", fontsize=10)
    return fig


def _profile(ax, rows, label, colour, **style):
    """One v(z) curve through the rows of one point (sorted by z), open markers if flagged."""
    curve = sorted(
        (r for r in rows if _status(r) == "ok" and r.get("z") is not None), key=lambda r: r["z"]
    )
    if not curve:
        if any(_status(r) == "failed" for r in rows):
            ax.plot([], [], label=f"{label}: failed, no profile", **FAILED)
        return
    flagged = any(r.get("flag") for r in curve)
    ax.errorbar(
        [r["z"] for r in curve],
        [r["v"] for r in curve],
        [_err({"err": r.get("err")}) for r in curve],
        capsize=2,
        color=colour,
        label=label + (" (flagged)" if flagged else ""),
        mfc="none" if flagged else None,
        **{"marker": "o", "ms": 3, **style},
    )


def gap_profiles_figure(rows, title):
    """rows: part, gap, mu_w, z, v, err (status, flag): one panel per wall friction mu_w, one
    v(z) curve per gap, and in every panel the cell periodic in depth and the 2D layer."""
    walls = [r for r in rows if r["part"] == WALLS]
    mus = sorted({r["mu_w"] for r in walls if r.get("mu_w") is not None}) or [None]
    fig, axes = plt.subplots(
        1,
        len(mus),
        figsize=(4.8 * len(mus) + 1.0, 4.8),
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    gaps = sorted({r["gap"] for r in walls if r.get("gap") is not None})
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, max(len(gaps), 1)))
    for ax, mu_w in zip(axes[0], mus):
        for gap, colour in zip(gaps, colours):
            mine = [r for r in walls if r.get("mu_w") == mu_w and r.get("gap") == gap]
            _profile(ax, mine, f"walls, D = {gap:g}", colour)
        periodic = [r for r in rows if r["part"] == PERIODIC]
        if periodic:
            period = next((r["gap"] for r in periodic if r.get("gap") is not None), None)
            label = "periodic in depth" + (f", period {period:g}" if period else "")
            _profile(ax, periodic, label, "k", ls="--", marker="D")
        _profile(ax, [r for r in rows if r["part"] == PLANE], "2D layer (disks)", "0.5", lw=2)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel(LABELS["z"])
        if mu_w is not None:
            ax.set_title(
                f"walls' friction μ_w = {mu_w:g}" + (" (frictionless)" if mu_w == 0 else ""),
                fontsize=9,
            )
        _legend(ax, ax.get_legend_handles_labels()[0])
    axes[0][0].set_ylabel(LABELS["v"])
    fig.suptitle(f"{title}\n{error_note(rows)}", fontsize=10)
    return fig

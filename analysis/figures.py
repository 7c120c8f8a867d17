# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The paper's figures drawn from sweep tables: contour maps of the overall flow (Figs. 2-4),
velocity profiles (Figs. 5, 6; see plots.profile_plot) and the figures beyond the paper (flow
against Gamma, control bases). Each function takes rows (dicts with float values) and a path."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from analysis import parameters  # noqa: E402

CONTOUR_INTERVAL = 0.013  # the paper's
STILL = 1e-9  # |flow| below this is no flow at all (round-off of zero)


def grid(rows, x, y, value="flow"):
    """Rows on a rectangular (x, y) grid -> sorted axes and the value matrix (NaN if missing)."""
    xs = sorted({float(r[x]) for r in rows})
    ys = sorted({float(r[y]) for r in rows})
    z = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        z[ys.index(float(r[y])), xs.index(float(r[x]))] = float(r[value])
    return np.array(xs), np.array(ys), z


def contour_levels(z, interval=CONTOUR_INTERVAL):
    lo = np.floor(np.nanmin(z) / interval)
    hi = np.ceil(np.nanmax(z) / interval)
    return np.arange(lo, hi + 1) * interval


def contour_figure(rows, x, y, path, title, interval=CONTOUR_INTERVAL, xlabel=None, ylabel=None):
    """Contours of the overall flow every `interval`: positive solid, negative dashed, the zero
    line thick; the sampled points are marked."""
    xs, ys, z = grid(rows, x, y)
    # below take-off the flow is zero to round-off (1e-15): contours there would trace noise
    still = np.abs(z) < STILL
    z_plot = np.where(still, np.nan, z)
    levels = contour_levels(z, interval)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    if len(xs) > 1 and len(ys) > 1 and np.isfinite(z_plot).sum() >= 4:
        top = np.nanmax(np.abs(z_plot))
        ax.contourf(xs, ys, z_plot, levels=levels, cmap="RdBu_r", alpha=0.35, vmin=-top, vmax=top)
        pos = [l for l in levels if l > 1e-12]
        neg = [l for l in levels if l < -1e-12]
        if pos:
            ax.contour(xs, ys, z_plot, levels=pos, colors="k", linestyles="solid", linewidths=0.8)
        if neg:
            ax.contour(xs, ys, z_plot, levels=neg, colors="k", linestyles="dashed", linewidths=0.8)
        if np.nanmin(z_plot) < 0 < np.nanmax(z_plot):
            ax.contour(xs, ys, z_plot, levels=[0.0], colors="k", linewidths=2.4)
    X, Y = np.meshgrid(xs, ys)
    ax.plot(X[~still], Y[~still], ".", color="0.4", ms=2)
    if still.any():
        ax.plot(
            X[still], Y[still], "x", color="0.3", ms=4, label="no flow: the layer stays on the base"
        )
        ax.legend(fontsize=7, loc="lower left")
    ax.set_xlabel(xlabel or x)
    ax.set_ylabel(ylabel or y)
    ax.set_title(
        f"{title}\ncontour interval {interval:g}; solid > 0, dashed < 0, thick = 0", fontsize=9
    )
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return xs, ys, z


DEFAULTS = parameters.defaults()


def flow_vs_gamma_figure(series, path, g=DEFAULTS["g"], amplitude=DEFAULTS["A"]):
    """series: {label: rows with f, flow, err}; the flow against Gamma = A (2 pi f)^2 / g (the
    deck's g and A unless given)."""
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for label, rows in series.items():
        rows = sorted(rows, key=lambda r: float(r["f"]))
        f = np.array([float(r["f"]) for r in rows])
        gamma = amplitude * (2 * np.pi * f) ** 2 / g
        ax.errorbar(
            gamma,
            [float(r["flow"]) for r in rows],
            [float(r["err"]) for r in rows],
            marker="o",
            ms=3,
            capsize=2,
            label=label,
        )
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axvline(1.0, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel("Gamma = A (2 pi f)^2 / g")
    ax.set_ylabel("overall flow")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def controls_figure(rows, path, title):
    """rows: dicts with label, flow, err: a bar per base variant."""
    fig, ax = plt.subplots(figsize=(5, 3.5))
    labels = [r["label"] for r in rows]
    ax.bar(
        labels,
        [float(r["flow"]) for r in rows],
        yerr=[float(r["err"]) for r in rows],
        capsize=4,
        color=["tab:orange", "tab:purple", "tab:gray", "tab:green"][: len(rows)],
    )
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_ylabel("overall flow")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)

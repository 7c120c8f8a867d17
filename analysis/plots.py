# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The paper's pictures: velocity profiles v(z) with block error bars (Figs. 5, 6) and
a snapshot of grains on the base with arrows for the stratified flow (Fig. 1)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from analysis.lammps_files import read_dump  # noqa: E402

SNAPSHOT_MIN_COUNT = 0.5  # levels with fewer grains on average get no arrow


def _profiles(ax, curves, min_count):
    for label, summary in curves:
        levels = summary.levels(min_count=min_count)
        if not levels:
            continue
        z, v, err = (np.array([getattr(l, k) for l in levels]) for k in ("z", "v", "err"))
        ax.errorbar(z, v, yerr=err, marker="o", ms=3, capsize=2, label=label)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("z")
    ax.legend(fontsize=8)


def profile_plot(curves, path, title="", min_count=0.5):
    """curves: list of (label, Summary). One v(z) curve each, with block standard errors, over
    the levels holding at least min_count grains on average."""
    profile_panels([(title, curves)], path, min_count=min_count)


def profile_panels(panels, path, title="", min_count=0.5):
    """panels: list of (panel title, curves) drawn side by side on one v axis (see
    profile_plot)."""
    fig, axes = plt.subplots(
        1, len(panels), figsize=(5 * len(panels), 4), sharey=True, squeeze=False
    )
    for ax, (panel_title, curves) in zip(axes[0], panels):
        _profiles(ax, curves, min_count)
        if panel_title:
            ax.set_title(panel_title)
    axes[0][0].set_ylabel("v")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def snapshot_plot(dump_path, summary, path, x_range=(0.0, 30.0), arrow_scale=20.0):
    """Grains and base disks in a window, with one arrow per level (length ~ level flow)."""
    d = read_dump(dump_path)
    lo, hi = x_range
    sel = (d["x"] >= lo - 1) & (d["x"] <= hi + 1)
    fig, ax = plt.subplots(figsize=(10, 4))
    for typ, face in ((1, "#d9a441"), (2, "#555555")):
        m = sel & (d["type"] == typ)
        patches = [Circle((x, y), r) for x, y, r in zip(d["x"][m], d["y"][m], d["radius"][m])]
        ax.add_collection(PatchCollection(patches, facecolor=face, edgecolor="k", lw=0.2))
    levels = summary.levels(min_count=SNAPSHOT_MIN_COUNT)
    reach = arrow_scale * max([abs(l.v) for l in levels] + [0.05])
    x_arrow = hi + 1.0 + reach
    for l in levels:
        ax.annotate(
            "",
            xy=(x_arrow + arrow_scale * l.v, l.z),
            xytext=(x_arrow, l.z),
            arrowprops=dict(arrowstyle="->", color="tab:blue" if l.v > 0 else "tab:red", lw=1.5),
        )
    ymax = max(d["y"][sel & (d["type"] == 1)].max() + 1, 6)
    ax.axvline(hi + 0.5, color="0.7", lw=0.5)
    ax.set_xlim(lo, x_arrow + reach + 0.5)
    ax.set_ylim(-0.5, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    p = summary.parameters
    ax.set_title(
        f"s = {p.get('s')}, h = {p.get('h')}, f = {p.get('f')}: arrows = level flow "
        f"(x{arrow_scale:g})",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)

# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Pictures of a run's flow field (analysis/flow_field.py): maps over one tooth at several
phases of the base cycle (the density as colour, the mean velocity as arrows, the tooth's
profile drawn from its geometry), and the level profiles of the flow and of the kinetic xy
stress side by side, with errors from the block series.

    /usr/bin/python3 -m analysis.field_plot RUN_DIR/field.json --out maps.png [--profiles p.png]
"""

import argparse
import math
import textwrap

import numpy as np

from analysis import figures, flow_field, parameters, uncertainty

plt = figures.plt
MIN_DENSITY = 0.05  # grains per unit area: the layer's top, and where arrows are drawn
ARROWS_ACROSS = 6  # arrows across a tooth at most, and at most one per unit of height


def coarse(values, fz, fx):
    """values (..., z, x) summed over groups of fz x fx bins (a last partial group kept)."""
    nz, nx = values.shape[-2:]
    rows = [values[..., k : k + fz, :].sum(axis=-2) for k in range(0, nz, fz)]
    v = np.stack(rows, axis=-2)
    cols = [v[..., k : k + fx].sum(axis=-1) for k in range(0, nx, fx)]
    return np.stack(cols, axis=-1)


def tooth(width, height, gentle):
    """The base's profile over one tooth at its lowest position: valley, peak, next valley."""
    return np.array([0.0, gentle * width, width]), np.array([0.0, height, 0.0])


def field_maps(field, path, tooth_height, gentle, phases=None, title=None):
    """One panel per phase bin (all, or those given): density in grains per unit area and the
    arrows (vx, vy) of the bins holding at least MIN_GRAINS grains (per tooth) on average."""
    g = field.grid
    phases = list(range(g["nphase"])) if phases is None else list(phases)
    density = flow_field.density(field).mean(axis=0)
    # the arrows on coarser bins: the mean velocity of groups of bins
    fx = math.ceil(g["nx"] / ARROWS_ACROSS)
    fz = max(1, math.ceil(1.0 / g["dz"]))
    count = coarse(field["count"].sum(axis=0), fz, fx)
    with np.errstate(invalid="ignore", divide="ignore"):
        vx = coarse(field["sum_vx"].sum(axis=0), fz, fx) / count
        vy = coarse(field["sum_vy"].sum(axis=0), fz, fx) / count
    dense = coarse(density, fz, fx) / (fz * fx) >= MIN_DENSITY
    x = (np.arange(count.shape[-1]) + 0.5) * fx * g["tooth_width"] / g["nx"]
    z = (np.arange(count.shape[-2]) + 0.5) * fz * g["dz"]
    occupied = np.nonzero((density[phases] >= MIN_DENSITY).any(axis=(0, 2)))[0]
    top = min(g["nz"], (occupied.max() + 3) if occupied.size else g["nz"]) * g["dz"]
    cols = min(4, len(phases))
    rows = math.ceil(len(phases) / cols)
    fig, axes = plt.subplots(
        rows, cols, figsize=(3.4 * cols, 3.4 * rows), squeeze=False, layout="constrained"
    )
    # colour and arrow scales from the bulk: a few bins where grains sit in the valleys would
    # otherwise set them
    vmax = np.nanpercentile(density[phases], 98)
    speed = np.nanpercentile(np.hypot(vx, vy)[phases][dense[phases]], 90)
    for ax, p in zip(axes.flat, phases):
        image = ax.imshow(
            density[p],
            origin="lower",
            extent=(0, g["tooth_width"], 0, g["nz"] * g["dz"]),
            aspect="auto",
            cmap="Greys",
            vmin=0,
            vmax=vmax,
        )
        shown = dense[p]
        X, Z = np.meshgrid(x, z)
        ax.quiver(
            X[shown],
            Z[shown],
            vx[p][shown],
            vy[p][shown],
            color="tab:red",
            angles="xy",
            scale_units="xy",
            scale=speed / (0.9 * fx * g["tooth_width"] / g["nx"]) if speed > 0 else 1.0,
            width=0.006,
        )
        if g["height"] == "moving" or p == 0:
            tx, ty = tooth(g["tooth_width"], tooth_height, gentle)
            ax.plot(tx, ty, color="tab:blue", lw=1.2)
        phase = field.phase_centres()[p]
        lift = 0.5 * (1 - math.cos(2 * math.pi * phase))
        ax.set_title(f"phase {phase:.3f}, base at {lift:.2f} x 2A", fontsize=8)
        ax.set_ylim(0, top)
        ax.set_xlabel("x mod w", fontsize=8)
        ax.set_ylabel(
            "z above the valley" if g["height"] == "moving" else "z at cycle start", fontsize=8
        )
    for ax in list(axes.flat)[len(phases) :]:
        ax.axis("off")
    fig.colorbar(image, ax=axes, shrink=0.8, label="grains per unit area")
    fig.suptitle(textwrap.fill(title or flow_field.summary_line(field), 100), fontsize=7)
    return figures.save(fig, path)


def level_profiles(field):
    """Per height bin (x and phase summed): z, the flow vx and its error (ratio of the block
    sums, uncertainty.ratio_error), the kinetic xy stress and its error (mean_error of the block
    values), the mean grain number; bins holding no grain in some block are left out."""
    s = field["sum_vx"].sum(axis=(1, 3))
    c = field["count"].sum(axis=(1, 3))
    stress = flow_field.level_kinetic_stress(field)
    counts = flow_field.level_counts(field).mean(axis=0)
    rows = []
    for l, z in enumerate(field.z_centres()):
        if not np.all(c[:, l] > 0):
            continue
        v = uncertainty.ratio_error(s[:, l], c[:, l])
        t = uncertainty.mean_error(stress[:, l])
        rows.append(
            dict(z=z, v=v.mean, v_err=v.error, stress=t.mean, stress_err=t.error, count=counts[l])
        )
    return rows


def profile_plot(field, path, title=None, min_count=0.5):
    rows = [r for r in level_profiles(field) if r["count"] >= min_count]
    fig, (a, b) = plt.subplots(1, 2, figsize=(8, 4), sharey=True)
    z = [r["z"] for r in rows]
    a.errorbar([r["v"] for r in rows], z, xerr=[r["v_err"] for r in rows], fmt="o-", ms=3)
    a.axvline(0, color="grey", lw=0.5)
    a.set_xlabel("flow vx")
    a.set_ylabel("z (height bin centre)")
    b.errorbar([r["stress"] for r in rows], z, xerr=[r["stress_err"] for r in rows], fmt="o-", ms=3)
    b.axvline(0, color="grey", lw=0.5)
    b.set_xlabel("kinetic xy stress")
    fig.suptitle(textwrap.fill(title or flow_field.summary_line(field), 100), fontsize=7)
    return figures.save(fig, path)


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "field", help="field.json of a run (fix flow/field or sawtooth-ref --field yes)"
    )
    ap.add_argument("--out", required=True, help="the maps' picture (png, pdf, svg)")
    ap.add_argument("--profiles", help="the level profiles' picture")
    ap.add_argument("--phases", help="phase bins to draw, e.g. 0,2,4,6 (default all)")
    d = parameters.defaults()
    ap.add_argument("--tooth_height", type=float, default=float(d["tooth_height"]))
    ap.add_argument("--gentle", type=float, default=float(d["gentle"]))
    a = ap.parse_args(argv)
    field = flow_field.Field.load(a.field)
    phases = [int(p) for p in a.phases.split(",")] if a.phases else None
    print(field_maps(field, a.out, a.tooth_height, a.gentle, phases))
    if a.profiles:
        print(profile_plot(field, a.profiles))


if __name__ == "__main__":
    main()

# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Pictures of a run's flow field (analysis/flow_field.py): maps over one tooth at several
phases of the base cycle (the density as colour, the mean velocity as arrows, the tooth's
profile drawn from its geometry); the level profiles of the flow and of the xy stress
(kinetic; contact and transfer where the run measured the forces) side by side, with errors
from the block series, and another engine's run of the same point beside them; and where the
run measured the forces, the contact stress across the planes between levels at each phase of
the cycle (profiles and a phase x height map). Each picture is drawn from a table (CSV)
written beside it, from which redraw draws it again.

    /usr/bin/python3 -m analysis.field_plot RUN_DIR/field.json [--out maps.png] \
        [--profiles p.png [--beside OTHER_RUN/field.json]] [--phase_stress s.png]

Each picture's table goes beside it (the same name ending in .csv).
"""

import argparse
import math
import textwrap
from pathlib import Path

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


def map_rows(field, phases=None):
    """The maps' table: per phase bin drawn (all, or those given), height bin up to two above
    the layer's top (the highest holding MIN_DENSITY at one of those phases) and x bin, the
    bin's centre, its density in grains per unit area, its grain-samples and mean velocity
    (sum v / count, None where empty), the height mode; the field's summary line in the first
    row."""
    g = field.grid
    phases = list(range(g["nphase"])) if phases is None else list(phases)
    density = flow_field.density(field).mean(axis=0)
    count = field["count"].sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        vx = field["sum_vx"].sum(axis=0) / count
        vy = field["sum_vy"].sum(axis=0) / count
    occupied = np.nonzero((density[phases] >= MIN_DENSITY).any(axis=(0, 2)))[0]
    top = min(g["nz"], occupied.max() + 3) if occupied.size else g["nz"]
    rows = []
    for p in phases:
        for iz, z in enumerate(field.z_centres()[:top]):
            for ix, x in enumerate(field.x_centres()):
                empty = count[p, iz, ix] == 0
                rows.append(
                    dict(
                        phase=field.phase_centres()[p],
                        z=z,
                        x=x,
                        density=density[p, iz, ix],
                        samples=count[p, iz, ix],
                        vx=None if empty else vx[p, iz, ix],
                        vy=None if empty else vy[p, iz, ix],
                        height=g["height"],
                    )
                )
    rows[0]["title"] = flow_field.summary_line(field)
    return rows


MAP_COLUMNS = ["phase", "z", "x", "density", "samples", "vx", "vy", "height", "title"]


def _grid(rows, name):
    values = np.array(sorted({r[name] for r in rows}))
    return values, {v: k for k, v in enumerate(values)}


def maps_figure(rows, tooth_height, gentle, title=None):
    """One panel per phase of the table (map_rows): density as grey, the mean velocity of
    groups of bins as arrows where the density is at least MIN_DENSITY, the tooth's profile."""
    phase, pi = _grid(rows, "phase")
    zs, zi = _grid(rows, "z")
    xs, xi = _grid(rows, "x")
    nx, nz = len(xs), len(zs)
    width, dz = 2 * xs[0] * nx, 2 * zs[0]
    moving = rows[0]["height"] == "moving"
    density = np.full((len(phase), nz, nx), np.nan)
    count = np.zeros_like(density)
    mx, mz = np.zeros_like(density), np.zeros_like(density)
    for r in rows:
        k = (pi[r["phase"]], zi[r["z"]], xi[r["x"]])
        density[k], count[k] = r["density"], r["samples"]
        if r["samples"]:
            mx[k], mz[k] = r["samples"] * r["vx"], r["samples"] * r["vy"]
    # the arrows on coarser bins: the mean velocity of groups of bins
    fx = math.ceil(nx / ARROWS_ACROSS)
    fz = max(1, math.ceil(1.0 / dz))
    c = coarse(count, fz, fx)
    with np.errstate(invalid="ignore", divide="ignore"):
        vx, vy = coarse(mx, fz, fx) / c, coarse(mz, fz, fx) / c
    dense = coarse(density, fz, fx) / (fz * fx) >= MIN_DENSITY
    x = (np.arange(c.shape[-1]) + 0.5) * fx * width / nx
    z = (np.arange(c.shape[-2]) + 0.5) * fz * dz
    cols = min(4, len(phase))
    nrows = math.ceil(len(phase) / cols)
    fig, axes = plt.subplots(
        nrows, cols, figsize=(3.4 * cols, 3.4 * nrows + 0.6), squeeze=False, layout="constrained"
    )
    # colour and arrow scales from the bulk: a few bins where grains sit in the valleys would
    # otherwise set them
    vmax = np.nanpercentile(density, 98)
    speed = np.nanpercentile(np.hypot(vx, vy)[dense], 90) if dense.any() else 0.0
    X, Z = np.meshgrid(x, z)
    for p, ax in enumerate(axes.flat[: len(phase)]):
        image = ax.imshow(
            density[p],
            origin="lower",
            extent=(0, width, 0, nz * dz),
            aspect="auto",
            cmap="Greys",
            vmin=0,
            vmax=vmax,
        )
        shown = dense[p]
        ax.quiver(
            X[shown],
            Z[shown],
            vx[p][shown],
            vy[p][shown],
            color="tab:red",
            angles="xy",
            scale_units="xy",
            scale=speed / (0.9 * fx * width / nx) if speed > 0 else 1.0,
            width=0.006,
        )
        if moving or p == 0:
            tx, ty = tooth(width, tooth_height, gentle)
            ax.plot(tx, ty, color="tab:blue", lw=1.2)
        lift = 0.5 * (1 - math.cos(2 * math.pi * phase[p]))
        ax.set_title(f"phase {phase[p]:.3f} cycles, base at {lift:.2f} x 2A", fontsize=8)
        ax.set_xlabel("x mod w (σ)", fontsize=8)
        ax.set_ylabel(
            "z above the valley (σ)" if moving else "z at the cycle's start (σ)", fontsize=8
        )
    for ax in list(axes.flat)[len(phase) :]:
        ax.axis("off")
    fig.colorbar(image, ax=axes, shrink=0.8, label="density (grains/σ²)")
    key = f"arrows: mean (vx, vy); an arrow of 0.9 x bin group width = {speed:.3g} σ/τ"
    fig.suptitle(textwrap.fill(f"{title or rows[0]['title']}; {key}", 90), fontsize=7)
    return fig


def field_maps(field, path, tooth_height, gentle, phases=None, title=None):
    """The maps of a field's phases (all, or those given) to path, their table beside it."""
    rows = map_rows(field, phases)
    figures.write_table(Path(path).with_suffix(".csv"), rows, MAP_COLUMNS)
    return figures.save(maps_figure(rows, tooth_height, gentle, title), path)


def level_profiles(field):
    """Per height bin (x and phase summed): z, the flow vx and its error (ratio of the block
    sums, uncertainty.ratio_error), the kinetic xy stress and its error (mean_error of the block
    values), the mean grain number; where the run measured the forces, at the plane below the
    bin (plane_z; not for the lowest bin, whose plane is the base's) the contact and transfer
    stresses with errors and the base's force on the levels above per unit length
    (flow_field.plane_stress); bins holding no grain in some block are left out."""
    s = field["sum_vx"].sum(axis=(1, 3))
    c = field["count"].sum(axis=(1, 3))
    stress = flow_field.level_kinetic_stress(field)
    counts = flow_field.level_counts(field).mean(axis=0)
    planes = flow_field.plane_stress(field) if field.forces is not None else None
    rows = []
    for l, z in enumerate(field.z_centres()):
        if not np.all(c[:, l] > 0):
            continue
        v = uncertainty.ratio_error(s[:, l], c[:, l])
        t = uncertainty.mean_error(stress[:, l])
        row = dict(z=z, v=v.mean, err=v.error, stress=t.mean, stress_err=t.error, count=counts[l])
        if planes is not None and l > 0:
            contact = uncertainty.mean_error(planes["contact"][:, l - 1])
            transfer = uncertainty.mean_error(planes["transfer"][:, l - 1])
            row.update(
                plane_z=l * field.grid["dz"],
                contact=contact.mean,
                contact_err=contact.error,
                transfer=transfer.mean,
                transfer_err=transfer.error,
                base_above=planes["base_above"][:, l - 1].mean(),
            )
        rows.append(row)
    return rows


PROFILE_COLUMNS = ["z", "v", "err", "stress", "stress_err", "count", "blocks", "title"]
PLANE_COLUMNS = ["plane_z", "contact", "contact_err", "transfer", "transfer_err", "base_above"]


ENGINE_NAMES = {"lammps": "LAMMPS", "reference": "kernel"}


def profiles_figure(rows, title=None):
    """The level profiles of the flow and of the xy stress side by side, from their table
    (profile_rows): the kinetic stress, and where measured the contact and transfer stresses
    across the planes between levels with the base's force on the levels above; rows of a
    second engine (profile_rows' beside) as open markers over the first's."""
    blocks = int(rows[0]["blocks"]) if rows else 0
    fig, (a, b) = plt.subplots(1, 2, figsize=(8, 4.4), sharey=True, layout="constrained")
    engines = list(dict.fromkeys(r.get("engine") for r in rows))
    main = [r for r in rows if r.get("engine") == engines[0]] if rows else []
    z = [r["z"] for r in main]
    first = f"level flow ({ENGINE_NAMES.get(engines[0], engines[0])})" if len(engines) > 1 else None
    a.errorbar(
        [r["v"] for r in main], z, xerr=[r["err"] for r in main], fmt="o-", ms=3, label=first
    )
    a.axvline(0, color="grey", lw=0.5)
    a.set_xlabel("v, level flow (σ/τ)")
    a.set_ylabel("z, height bin centre (σ)")
    b.errorbar(
        [r["stress"] for r in main],
        z,
        xerr=[r["stress_err"] for r in main],
        fmt="o-",
        ms=3,
        label="kinetic (bin mean of -m vx vy)",
    )
    for k, engine in enumerate(engines):
        mine = [r for r in rows if r.get("engine") == engine]
        planes = [r for r in mine if r.get("plane_z") is not None]
        if not planes:
            continue
        who = f" ({ENGINE_NAMES.get(engine, engine)})" if len(engines) > 1 else ""
        if k > 0:
            a.errorbar(
                [r["v"] for r in mine],
                [r["z"] for r in mine],
                xerr=[r["err"] for r in mine],
                fmt="o",
                mfc="none",
                ms=5,
                color="tab:purple",
                label="level flow" + who,
            )
            a.legend(fontsize=7, loc="best")
        pz = [r["plane_z"] for r in planes]
        for name, label, colour in (
            ("contact", "contact, across the plane", "tab:orange"),
            ("transfer", "transfer at the minima, across the plane", "tab:green"),
        ):
            b.errorbar(
                [r[name] for r in planes],
                pz,
                xerr=[r[name + "_err"] for r in planes],
                fmt="s-" if k == 0 else "D",
                mfc=None if k == 0 else "none",
                ms=3 if k == 0 else 5,
                color=colour,
                label=label + who,
            )
        b.plot(
            [r["base_above"] for r in planes],
            pz,
            "k--" if k == 0 else "k:",
            lw=1,
            label="base's force on the levels above / L" + who,
        )
    if any(r.get("plane_z") is not None for r in rows):
        b.legend(fontsize=6 if len(engines) > 1 else 7, loc="best")
    b.axvline(0, color="grey", lw=0.5)
    b.set_xlabel("xy stress (m/τ²)")
    _block_note(fig, rows, blocks, title, 110)
    return fig


def _block_note(fig, rows, blocks, title, width):
    """The figure's title: its run's (or the given one) and what its error bars are."""
    note = (
        f"error bars: ±1 standard error of the {blocks} block values of one run (reblocked; "
        "unchecked by replicas: a lower bound)"
    )
    head = title or (rows[0]["title"] if rows else "")
    fig.suptitle(textwrap.fill(f"{head}; {note}", width), fontsize=7)


def profile_rows(field, min_count=0.5, beside=None):
    """The profiles' table: the levels holding at least min_count grains on average, of the
    field and then of beside (another engine's run of the same point, or None)."""
    title = flow_field.summary_line(field)
    if beside is not None:
        title += "; beside it " + flow_field.summary_line(beside)
    return [
        dict(r, blocks=f.blocks_done, title=title, engine=f.meta["engine"])
        for f in ([field] if beside is None else [field, beside])
        for r in level_profiles(f)
        if r["count"] >= min_count
    ]


def profile_plot(field, path, title=None, min_count=0.5, beside=None):
    """The level profiles of a field (and of beside, another engine's run of the same point)
    to path, their table beside it."""
    rows = profile_rows(field, min_count, beside)
    columns = PROFILE_COLUMNS + ["engine"]
    columns += PLANE_COLUMNS if field.forces is not None else []
    figures.write_table(Path(path).with_suffix(".csv"), rows, columns)
    return figures.save(profiles_figure(rows, title), path)


def phase_stress_rows(field, min_count=0.5):
    """The per-phase stresses' table (flow_field.phase_plane_stress): per phase bin and plane
    below a level holding at least min_count grains on average (not the lowest level's, which
    is the base's), the phase bin's centre, the plane's height, the contact stress in that
    phase with its error (reblocked block values), the base's force on the levels above per
    unit length in that phase, and the transfer stress, which acts at the minima only, as its
    mean over the cycle, with its error."""
    stress = flow_field.phase_plane_stress(field)
    contact = flow_field.block_mean(stress["contact"])
    base = stress["base_above"].mean(axis=0)
    transfer = flow_field.block_mean(stress["transfer"])
    counts = flow_field.level_counts(field).mean(axis=0)
    title = flow_field.summary_line(field)
    rows = []
    for p, phase in enumerate(field.phase_centres()):
        for l in range(1, field.grid["nz"]):
            if counts[l] < min_count:
                continue
            rows.append(
                dict(
                    phase=phase,
                    plane_z=l * field.grid["dz"],
                    contact=contact.mean[p, l - 1],
                    contact_err=contact.err[p, l - 1],
                    base_above=base[p, l - 1],
                    transfer=transfer.mean[l - 1],
                    transfer_err=transfer.err[l - 1],
                    blocks=field.blocks_done,
                    title=title,
                )
            )
    return rows


PHASE_COLUMNS = [
    "phase",
    "plane_z",
    "contact",
    "contact_err",
    "base_above",
    "transfer",
    "transfer_err",
    "blocks",
    "title",
]


PROFILE_PHASES = 4  # phases drawn as profiles (evenly spaced); the map shows them all


def phase_stress_figure(rows, title=None):
    """From the per-phase table (phase_stress_rows): the contact stress across the planes at
    PROFILE_PHASES evenly spaced phases as profiles, with the cycle's mean and the transfer
    stress (its mean over the cycle), and at every phase as a phase x height map; the colour
    scale is clipped at the 95th percentile of |stress| (the planes next to the base take
    more), and says so."""
    phase, pi = _grid(rows, "phase")
    zs, zi = _grid(rows, "plane_z")
    contact = np.full((len(zs), len(phase)), np.nan)
    err = np.full_like(contact, np.nan)
    transfer = np.full(len(zs), np.nan)
    for r in rows:
        contact[zi[r["plane_z"]], pi[r["phase"]]] = r["contact"]
        err[zi[r["plane_z"]], pi[r["phase"]]] = r["contact_err"]
        transfer[zi[r["plane_z"]]] = r["transfer"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 4.4), sharey=True, layout="constrained")
    drawn = range(0, len(phase), max(1, len(phase) // PROFILE_PHASES))
    colours = plt.get_cmap("hsv")(np.linspace(0.0, 1.0, len(phase), endpoint=False))
    for p in drawn:
        ph = phase[p]
        a.errorbar(
            contact[:, p],
            zs,
            xerr=err[:, p],
            fmt=".-",
            ms=3,
            lw=0.8,
            color=colours[p],
            label=f"phase {ph:.3f}",
        )
    a.plot(np.nanmean(contact, axis=1), zs, "k-", lw=1.6, label="contact, mean over the phases")
    a.plot(transfer, zs, "k--", lw=1.2, label="transfer at the minima, mean over the cycle")
    a.axvline(0, color="grey", lw=0.5)
    a.set_xlabel("contact xy stress across the plane (m/τ²)")
    a.set_ylabel("plane height above the valley line (σ)")
    a.legend(fontsize=6, loc="upper right")
    finite = np.abs(contact[np.isfinite(contact)])
    limit = float(np.percentile(finite, 95)) if finite.size else 1.0
    dz = zs[1] - zs[0] if len(zs) > 1 else 1.0
    edges_z = np.append(zs - dz / 2, zs[-1] + dz / 2)
    edges_p = np.linspace(0.0, 1.0, len(phase) + 1)
    image = b.pcolormesh(
        edges_p, edges_z, contact, cmap="RdBu_r", vmin=-limit, vmax=limit, shading="flat"
    )
    b.set_xlabel("phase of the base cycle (cycles; 0: base lowest)")
    fig.colorbar(
        image, ax=b, label=f"contact xy stress, clipped at ±{limit:.2g} (m/τ²)", shrink=0.9
    )
    blocks = int(rows[0]["blocks"]) if rows else 0
    _block_note(fig, rows, blocks, title, 120)
    return fig


def phase_stress_plot(field, path, title=None, min_count=0.5):
    """The per-phase contact stresses of a field to path, their table beside it."""
    rows = phase_stress_rows(field, min_count)
    figures.write_table(Path(path).with_suffix(".csv"), rows, PHASE_COLUMNS)
    return figures.save(phase_stress_figure(rows, title), path)


def redraw(png):
    """The figure of a picture this module drew, from the table beside it, and its style
    (profiles or maps)."""
    rows = figures.read_table(Path(png).with_suffix(".csv"))
    if rows and "stress" in rows[0]:
        return profiles_figure(rows), "profiles"
    if rows and "plane_z" in rows[0]:
        return phase_stress_figure(rows), "profiles"
    d = parameters.defaults()
    return maps_figure(rows, float(d["tooth_height"]), float(d["gentle"])), "maps"


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "field", help="field.json of a run (fix flow/field or sawtooth-ref --field yes)"
    )
    ap.add_argument("--out", help="the maps' picture (png, pdf, svg), its table beside it")
    ap.add_argument("--profiles", help="the level profiles' picture, its table beside it")
    ap.add_argument(
        "--beside", help="field.json of another engine's run of the same point, for --profiles"
    )
    ap.add_argument(
        "--phase_stress",
        help="the contact stresses per phase (a run with the forces), its table beside it",
    )
    ap.add_argument("--phases", help="phase bins to draw, e.g. 0,2,4,6 (default all)")
    d = parameters.defaults()
    ap.add_argument("--tooth_height", type=float, default=float(d["tooth_height"]))
    ap.add_argument("--gentle", type=float, default=float(d["gentle"]))
    a = ap.parse_args(argv)
    field = flow_field.Field.load(a.field)
    phases = [int(p) for p in a.phases.split(",")] if a.phases else None
    if not (a.out or a.profiles or a.phase_stress):
        ap.error(
            "nothing to draw: give --out (the maps), --profiles (the level profiles) or "
            "--phase_stress (the stresses per phase)"
        )
    if a.beside and not a.profiles:
        ap.error("--beside goes with --profiles")
    if a.out:
        print(field_maps(field, a.out, a.tooth_height, a.gentle, phases))
    if a.profiles:
        beside = flow_field.Field.load(a.beside) if a.beside else None
        print(profile_plot(field, a.profiles, beside=beside))
    if a.phase_stress:
        print(phase_stress_plot(field, a.phase_stress))


if __name__ == "__main__":
    main()

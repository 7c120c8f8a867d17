# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""python3 -m analysis movie: a few base cycles of a scene as an animation (MP4 through ffmpeg,
GIF where ffmpeg is missing): grains coloured by the level they hold for the cycle (with their
colour key), the base drawn at its phase from its geometry (the dump need not hold it), the
measured level flows as arrows with their key, on axes in grain diameters."""

import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.colors import BoundaryNorm  # noqa: E402

from analysis import engines, figures, model, parameters, paths, plots  # noqa: E402
from analysis.lammps_files import iter_dump_frames  # noqa: E402
from analysis.model import base_height, base_phase, levels_at_minimum  # noqa: E402

GRAIN_TYPE = plots.GRAIN_TYPE
ARROW_REACH = 0.25  # the longest arrow spans this fraction of the window shown
MIN_COUNT = 2.0  # levels holding fewer grains on average get no arrow (as in Figs. 5, 6)
DEFAULTS = parameters.defaults()


def frame_interval(steps_per_cycle, frames_per_cycle):
    """Steps between frames: the largest divisor of a cycle giving at least frames_per_cycle
    frames, so that every base minimum is a frame (levels are assigned there)."""
    if frames_per_cycle < 1:
        raise ValueError(f"frames per cycle must be >= 1, got {frames_per_cycle}")
    best = 1
    for d in range(1, steps_per_cycle + 1):
        if steps_per_cycle % d == 0 and steps_per_cycle // d >= frames_per_cycle:
            best = d
    return best


def assign_levels(frames, steps_per_cycle, y0, dz):
    """Per frame, the level of every grain (by id): reassigned at each frame on a base minimum,
    kept until the next. Frames before the first minimum get the levels of that minimum."""
    current = None
    out = []
    pending = []
    for fr in frames:
        grains = fr["type"] == GRAIN_TYPE
        if fr["step"] % steps_per_cycle == 0:
            current = dict(
                zip(fr["id"][grains].astype(int), levels_at_minimum(fr["y"][grains], y0, dz))
            )
            for p in pending:
                out[p] = current
            pending = []
        if current is None:
            pending.append(len(out))
        out.append(current)
    if pending:
        raise ValueError("the dump holds no frame at a base minimum: levels cannot be assigned")
    return out


def level_key(nlevels):
    """The colour map and norm of the levels 0 .. nlevels-1, one colour each."""
    cmap = plt.get_cmap("viridis", max(nlevels, 2))
    return cmap, BoundaryNorm(np.arange(-0.5, max(nlevels, 2) + 0.5), cmap.N)


def frame_figure(frames, levels, summary, x_range):
    """The movie's figure and its draw(k), which draws frame k: the grains in the window x_range
    coloured by their level (a colour bar names the levels), the base drawn at its phase from its
    geometry, the level flows as arrows carried with the base and their key, axes in sigma."""
    lo, hi = x_range
    values = plots.run_values(summary)
    steps_per_cycle = int(summary.data["steps_per_cycle"])
    amplitude = float(values["A"])
    nlev = max(max(lv.values(), default=0) for lv in levels) + 1
    cmap, norm = level_key(nlev)
    flows = [(l.z, l.v) for l in summary.levels(min_count=MIN_COUNT)]
    reach = ARROW_REACH * (hi - lo)
    scale = reach / max([abs(v) for _, v in flows] + [1e-3])
    x_arrow = hi + 1.0 + reach
    top = max(float(fr["y"][fr["type"] == GRAIN_TYPE].max()) for fr in frames) + 0.5
    top = max([top] + [z + 2 * amplitude for z, _ in flows]) + 1.0
    span = x_arrow + reach + 0.5 - lo
    fig, ax = plt.subplots(figsize=(10, 10 * (top + 1.2) / span + 1.4), layout="constrained")
    bar = fig.colorbar(
        ScalarMappable(norm=norm, cmap=cmap),
        ax=ax,
        ticks=range(nlev),
        location="bottom",
        shrink=0.5,
        aspect=40,
    )
    bar.set_label(f"level held this cycle (dz = {float(values['dz']):g} σ)", fontsize=8)
    bar.ax.tick_params(labelsize=6)
    disks = model.base_disks(values)
    disks = disks[(disks[:, 0] >= lo - 1) & (disks[:, 0] <= hi + 1)]

    def draw(k):
        ax.clear()
        fr, lv = frames[k], levels[k]
        sel = (fr["x"] >= lo - 1) & (fr["x"] <= hi + 1) & (fr["type"] == GRAIN_TYPE)
        grains = {c: fr[c][sel] for c in ("x", "y", "radius")}
        colours = [cmap(norm(lv.get(int(i), 0))) for i in fr["id"][sel]]
        phase = base_phase(fr["step"], steps_per_cycle)
        y_base = base_height(phase, amplitude)
        figures.draw_scene(ax, grains, disks + [0.0, y_base], float(values["base_d"]), colours)
        # arrows at the level centres, carried with the base (levels are measured from it)
        figures.arrows(ax, flows, x_arrow, scale, y_shift=y_base, key_y=top - 0.5)
        ax.axvline(hi + 0.5, color="0.7", lw=0.5)
        ax.set_xlim(lo, x_arrow + reach + 0.5)
        ax.set_ylim(-0.6, top + 0.6)
        ax.set_aspect("equal")
        ax.set_xlabel(figures.LABELS["x"], fontsize=8)
        ax.set_ylabel(figures.LABELS["y"], fontsize=8)
        ax.tick_params(labelsize=7)
        ax.set_title(
            f"cycle {fr['step'] // steps_per_cycle}, base phase {phase:.2f} (y_base = "
            f"{y_base:.2f} σ); arrows: level flow, carried with the base",
            fontsize=8,
        )

    return fig, draw


def render(frames, levels, summary, path, x_range, fps=20, dpi=100):
    """Draws the frames into path (.mp4 through ffmpeg, .gif through Pillow)."""
    fig, draw = frame_figure(frames, levels, summary, x_range)
    anim = animation.FuncAnimation(fig, draw, frames=len(frames))
    path = Path(path)
    if path.suffix == ".mp4":
        anim.save(path, writer=animation.FFMpegWriter(fps=fps, bitrate=1800), dpi=dpi)
    else:
        anim.save(path, writer=animation.PillowWriter(fps=fps), dpi=dpi)
    plt.close(fig)
    return path


def add_parser(sub):
    p = sub.add_parser("movie", help="animate a few base cycles of a scene (MP4, or GIF)")
    p.add_argument("--f", type=float, default=DEFAULTS["f"])
    p.add_argument("--s", type=int, default=40)
    p.add_argument("--h", type=int, default=8)
    p.add_argument("--width", type=float, default=DEFAULTS["width"], help="system width L")
    p.add_argument(
        "--window",
        type=float,
        default=30.0,
        help="width of the part shown, from x = 0 (the whole system if larger)",
    )
    p.add_argument("--equilibrate", type=int, default=40, help="cycles discarded")
    p.add_argument(
        "--measure",
        type=int,
        default=40,
        help="cycles measured for the level-flow arrows; the movie shows the last ones",
    )
    p.add_argument("--shown", type=int, default=4, help="base cycles in the movie")
    p.add_argument("--frames-per-cycle", type=int, default=25)
    p.add_argument("--engine", type=engines.lammps_argument, default="launcher")
    p.add_argument(
        "--format",
        choices=["auto", "mp4", "gif"],
        default="auto",
        help="auto: MP4 where ffmpeg is installed, GIF otherwise",
    )
    p.add_argument("--dpi", type=int, default=100, help="pixels per inch (the frame is 10 in wide)")
    p.add_argument(
        "--out", default="runs/movie", type=paths.caller_path, help="output directory (runs/movie)"
    )
    p.set_defaults(run=run)


def movie_format(requested):
    if requested == "auto":
        return "mp4" if shutil.which("ffmpeg") else "gif"
    if requested == "mp4" and not shutil.which("ffmpeg"):
        raise ValueError("--format mp4 needs ffmpeg (apt-get install ffmpeg); use --format gif")
    return requested


def run(args):
    for name, value, low in (
        ("--shown", args.shown, 1),
        ("--equilibrate", args.equilibrate, 0),
        ("--measure", args.measure, 1),
        ("--dpi", args.dpi, 10),
        ("--frames-per-cycle", args.frames_per_cycle, 1),
    ):
        if value < low:
            print(f"movie: {name} must be an integer >= {low}, got {value}", file=sys.stderr)
            return 2
    if args.shown > args.measure:
        print(
            f"movie: --shown ({args.shown}) must not exceed --measure ({args.measure})",
            file=sys.stderr,
        )
        return 2
    if not args.window > 0:
        print(f"movie: --window must be > 0, got {args.window}", file=sys.stderr)
        return 2
    try:
        fmt = movie_format(args.format)
    except ValueError as e:
        print(f"movie: {e}", file=sys.stderr)
        return 2
    out = args.out
    cycles = args.equilibrate + args.measure
    steps_per_cycle = parameters.steps_per_cycle(args.f, DEFAULTS["dt"])
    every = frame_interval(steps_per_cycle, args.frames_per_cycle)
    params = dict(
        f=args.f,
        s=args.s,
        h=args.h,
        width=args.width,
        cycles=cycles,
        equilibrate=args.equilibrate,
        blocks=1,
        dump_every=every,
        dump_start=cycles - args.shown,
    )
    engine = engines.get(args.engine)
    print(f"running {params} ({engine.name}) into {out} ...", flush=True)
    res = engine.run_scene({**params, **parameters.no_restarts(engine)}, out)
    if res.returncode != 0:
        print("\n".join(res.output.splitlines()[-20:]), file=sys.stderr)
        return 1
    summary = res.summary()
    if summary.protocol["steps_per_cycle"] != steps_per_cycle:
        print(
            f"movie: the run used {summary.protocol['steps_per_cycle']} steps per cycle, "
            f"expected {steps_per_cycle}",
            file=sys.stderr,
        )
        return 1
    frames = [
        dict(columns, step=step) for step, columns in iter_dump_frames(out / "trajectory.dump")
    ]
    levels = assign_levels(frames, steps_per_cycle, y0=0.0, dz=float(summary.parameters["dz"]))
    path = render(
        frames,
        levels,
        summary,
        out / f"movie.{fmt}",
        x_range=(0.0, min(args.window, args.width)),
        dpi=args.dpi,
    )
    print(f"wrote {path} ({len(frames)} frames, {args.shown} cycles)")
    return 0

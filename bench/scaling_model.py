#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Benchmark and model of one large scene on many MPI ranks. `measure` settles the scene deck's
layer (h = 32, s = 20, f = 0.5) at two widths on this machine, times it on 1 and 2 ranks, times
what a ghost atom costs on one rank, and sets it up on more ranks (up to 64, oversubscribed: only
their atom counts are used), then writes what it found to a JSON file; `predict` reads that file
and prints the strong scaling (a fixed scene, P = 1 to 4096 ranks) and the weak scaling (grains
per rank fixed) of LAMMPS's domain decomposition on a network given by its latency and
bandwidth (assumed, never measured here), where it stops scaling and why, and how well the model
reproduces the measured points."""

import argparse
import bisect
import json
import math
import os
import re
import statistics
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis import engines, parameters  # noqa: E402
from bench.timing import breakdown, cpu_share, loop_time, neighbor_builds  # noqa: E402

# What a ghost atom costs the messages, from the code (atom_style sphere, comm_modify vel yes,
# newton on; 8-byte values): each step x, v and omega go out to the ghosts (forward) and their
# force and torque come back (reverse); at a reneighbouring the ghosts are sent afresh (borders:
# x, tag, type, mask, radius, rmass, v, omega) instead of a forward.
FORWARD_BYTES = 9 * 8
REVERSE_BYTES = 6 * 8
BORDER_BYTES = 14 * 8
# Global reductions (small MPI_Allreduce calls) per step: LAMMPS's displacement check
# (neigh_modify every 1 check yes) at every step, fix flow/strata's agreement on stops every 10
# steps; per base cycle fix flow/strata's sums and the grain count. The other fixes reduce only
# at set-up, and thermo output is too rare to count.
REDUCTIONS_PER_STEP = 1 + 1 / 10
REDUCTIONS_PER_CYCLE = 2
# Held on every rank whatever its share, from the code: per atom of the whole scene (grains and
# base disks) fix base/contact's state by tag (64 bytes) and LAMMPS's atom map (atom_modify map
# array, 4 bytes); per base disk fix base/contact's copy of the base and its tags (32 + 4 bytes).
REPLICATED_PER_ATOM = 64 + 4
REPLICATED_PER_DISK = 32 + 4


@dataclass(frozen=True)
class Network:
    """An interconnect as the model sees it: one message costs latency + bytes / bandwidth, a
    small reduction latency per stage of ceil(log2 P) stages. Typical values, assumed."""

    latency: float  # s
    bandwidth: float  # bytes/s
    what: str


NETWORKS = {
    "node": Network(5e-7, 5e9, "ranks of one node through shared memory (Open MPI, typical)"),
    "infiniband": Network(1.5e-6, 1.2e10, "InfiniBand EDR/HDR between nodes (typical MPI figures)"),
    "ethernet": Network(3e-5, 1.1e9, "10 Gb/s Ethernet with TCP (typical MPI figures)"),
}


@dataclass(frozen=True)
class Scene:
    """What the model needs of a scene and of this machine's LAMMPS, all measured by `measure`:
    grains and base disks per unit width, the box height, the grains' heights (sorted, as
    fractions of the box height from its bottom), the ghost cutoff, steps between
    reneighbourings, steps per cycle, the CPU time of a grain-step and of a ghost-step on one
    rank, and the imbalance (busiest rank's grains over the mean, less 1) times the square root
    of the grains a rank holds, as measured on the 1D decompositions."""

    grains_per_width: float
    disks_per_width: float
    box_height: float
    heights: tuple
    cutoff: float
    steps_per_build: float
    steps_per_cycle: int
    grain_step: float  # s
    ghost_step: float  # s
    imbalance: float


def lammps_grid(ranks: int, lx: float, ly: float) -> tuple:
    """The px x py grid LAMMPS picks for a 2D box lx x ly on `ranks` ranks (processors * *): the
    factorisation with the smallest subdomain perimeter lx/px + ly/py, the first one found with
    px ascending on a tie (procmap.cpp)."""
    best, best_surf = None, math.inf
    for px in range(1, ranks + 1):
        if ranks % px == 0:
            surf = lx / px + ly / (ranks // px)
            if surf < best_surf:
                best, best_surf = (px, ranks // px), surf
    return best


def fraction_between(heights: tuple, lo: float, hi: float) -> float:
    """The fraction of the grains whose height (a sorted sample, as fractions of the box height)
    is in [lo, hi)."""
    return (bisect.bisect_left(heights, hi) - bisect.bisect_left(heights, lo)) / len(heights)


def hops(width: float, cutoff: float) -> int:
    """Swaps per side of a subdomain `width` wide: LAMMPS sends ghosts on through further
    neighbours while the cutoff reaches past them."""
    return max(1, math.ceil(cutoff / width - 1e-12))


def rank_load(scene: Scene, grains: float, ranks: int, grid: tuple) -> dict:
    """The busiest rank of a scene of `grains` grains on a px x py grid: its grains and ghosts.
    Along x every column holds the same share on average, with the measured imbalance; along y
    the rows hold what the grains' heights put in them."""
    px, py = grid
    width = grains / scene.grains_per_width
    share = grains / px
    cut = scene.cutoff / scene.box_height
    rows = [fraction_between(scene.heights, r / py, (r + 1) / py) for r in range(py)]
    row = max(range(py), key=lambda r: rows[r])
    owned = share * rows[row]
    if px > 1:  # the columns' counts differ; one rank holds them all
        owned *= 1 + scene.imbalance / math.sqrt(max(owned, 1.0))
    # x is periodic: on one rank the images of its own column are its ghosts
    ghosts = 2 * scene.grains_per_width * scene.cutoff * rows[row]
    if py > 1:
        lo, hi = row / py, (row + 1) / py
        ghosts += share * (
            fraction_between(scene.heights, lo - cut, lo)
            + fraction_between(scene.heights, hi, hi + cut)
        )
    return dict(owned=owned, ghosts=ghosts, width=width / px, hops=hops(width / px, scene.cutoff))


def step_time(scene: Scene, grains: float, ranks: int, network: Network, grid=None) -> dict:
    """Seconds per step on `ranks` ranks (grid: px x py, default 1D along x), by part: the busiest
    rank's compute (its grains) and ghost work (its ghosts) at this machine's CPU cost, the messages to its
    neighbours (forward and reverse every step, borders at reneighbourings), the global
    reductions (latency x ceil(log2 P)), and their total."""
    grid = grid or (ranks, 1)
    load = rank_load(scene, grains, ranks, grid)
    compute = scene.grain_step * load["owned"]
    ghost_work = scene.ghost_step * load["ghosts"]
    messages = reductions = 0.0
    if ranks > 1:
        dims = (grid[0] > 1) + (grid[1] > 1)
        swaps = 2 * dims * load["hops"]  # messages of one forward (or reverse) comm
        a, b = network.latency, network.bandwidth
        forward = swaps * a + load["ghosts"] * FORWARD_BYTES / b
        reverse = swaps * a + load["ghosts"] * REVERSE_BYTES / b
        # a reneighbouring: exchange with the next neighbours (counts and atoms, each way, per
        # cut dimension) and borders through every hop (counts and ghosts) instead of a forward
        exchange = 4 * dims * a
        rebuild = exchange + 2 * swaps * a + load["ghosts"] * BORDER_BYTES / b - forward
        messages = forward + reverse + rebuild / scene.steps_per_build
        per_step = REDUCTIONS_PER_STEP + REDUCTIONS_PER_CYCLE / scene.steps_per_cycle
        reductions = per_step * a * math.ceil(math.log2(ranks))
    total = compute + ghost_work + messages + reductions
    return dict(
        compute=compute,
        ghost_work=ghost_work,
        messages=messages,
        reductions=reductions,
        total=total,
        **load,
    )


def efficiency(scene: Scene, grains: float, ranks: int, network: Network, grid=None) -> float:
    """Parallel efficiency T(1) / (P T(P)) of a scene of `grains` grains."""
    one = step_time(scene, grains, 1, network)["total"]
    return one / (ranks * step_time(scene, grains, ranks, network, grid)["total"])


def replicated_bytes(scene: Scene, grains: float) -> float:
    """Bytes every rank holds for the whole scene, whatever its share (from the code)."""
    disks = grains / scene.grains_per_width * scene.disks_per_width
    return REPLICATED_PER_ATOM * (grains + disks) + REPLICATED_PER_DISK * disks


# ---------------------------------------------------------------------------------------------
# Measuring: the scene settled on one rank, then timed or only set up on more

SCENE_VARS = dict(h=32, s=20, f=0.5)
STEPS_PER_CYCLE = parameters.steps_per_cycle(SCENE_VARS["f"], parameters.defaults()["dt"])
HEAD = engines.DECK_HEAD
SETTLE = (
    HEAD + "include ${inputs}/scene.lmp\ninclude ${inputs}/dynamics.lmp\n"
    "thermo ${nsteps}\nrun ${nsteps}\nwrite_restart settled.restart\n"
)
# from the settled state: processors (the grid, or LAMMPS's own choice in place of the deck's
# columns), the deck's dynamics, a run
# (0 steps: only set up), its ghost cutoff, and which rank owns each grain at its end
RUN = (
    HEAD + 'if "${px} > 0" then "processors ${px} ${py} 1" else "processors * * 1"\n'
    "read_restart ${state}\nreset_timestep 0\ninclude ${inputs}/dynamics.lmp\n"
    'if "${cutoff} > 0" then "comm_modify cutoff ${cutoff}"\n'
    'if "${steps} > 0" then "include ${inputs}/measure.lmp"\n'
    "thermo 100000\nrun ${steps}\ninfo communication\nwrite_dump grains custom owners.dump proc y\n"
)


def parse_run(log: str, dump: str) -> dict:
    """What a run's log and owners dump say: the grid, the ghost cutoff, per-rank ghosts (ave,
    max), the grains each rank owns, their heights, the box, memory per rank, and for a timed run
    its loop time, CPU share, sections and list builds."""
    grid = re.search(r"(\d+) by (\d+) by 1 MPI processor grid", log)
    ghost = re.search(r"Nghost:\s+([0-9.]+) ave\s+([0-9.]+) max", log)
    box = re.search(r"orthogonal box = \(\S+ (\S+) \S+\) to \((\S+) (\S+) \S+\)", log)
    memory = re.findall(r"memory allocation \(min/avg/max\) = \S+ \| (\S+) \|", log)
    lines = dump.splitlines()
    start = lines.index(next(line for line in lines if line.startswith("ITEM: ATOMS"))) + 1
    ranks = int(grid.group(1)) * int(grid.group(2))
    owned, heights = [0] * ranks, []
    ylo, yhi = float(box.group(1)), float(box.group(3))
    for line in lines[start:]:
        proc, y = line.split()
        owned[int(proc)] += 1
        heights.append((float(y) - ylo) / (yhi - ylo))
    point = dict(
        atoms=int(re.search(r"^\s+(\d+) atoms$", log, re.M).group(1)),
        grid=[int(grid.group(1)), int(grid.group(2))],
        cutoff=float(re.search(r"Communication cutoff = ([0-9.]+)", log).group(1)),
        ghosts=[float(ghost.group(1)), float(ghost.group(2))],
        owned=owned,
        heights=sorted(heights),
        box=[float(box.group(2)), yhi - ylo],
        memory_mb=float(memory[-1]),
    )
    steps = int(re.findall(r"Loop time of \S+ on \d+ procs for (\d+) steps", log)[-1])
    if steps:
        point.update(
            steps=steps,
            loop=loop_time(log),
            cpu=loop_time(log) * cpu_share(log) * ranks,
            sections=breakdown(log),
            builds=neighbor_builds(log),
        )
    return point


def run(launcher, state, cwd, width, ranks=1, steps=0, grid=None, cutoff=None) -> dict:
    """One run from a settled state; the grid as given (px, py) or LAMMPS's choice."""
    variables = dict(
        SCENE_VARS,
        width=width,
        state=state,
        steps=steps,
        out=cwd,
        cycles=max(1, steps // STEPS_PER_CYCLE),
        equilibrate=0,
        blocks=1,
        px=grid[0] if grid else 0,
        py=grid[1] if grid else 0,
        cutoff=cutoff or 0,
    )
    res = launcher.run_deck(RUN, cwd, variables=variables, ranks=ranks, timeout=3600).check()
    return parse_run(res.stdout, (Path(cwd) / "owners.dump").read_text())


def measure(args) -> dict:
    launcher = engines.get("launcher")
    if launcher.missing():
        sys.exit(launcher.missing())
    found = dict(
        engine=launcher.provenance(),
        load_average=os.getloadavg()[0],
        settle_cycles=args.settle,
        steps=args.steps,
        rounds=args.rounds,
        points=[],
    )
    work = args.work.resolve()
    work.mkdir(parents=True, exist_ok=True)
    states = {}
    for width in (args.small, args.large):
        cwd = work / f"settle-{width:g}-{args.settle}"
        if not (cwd / "settled.restart").is_file():
            launcher.run_deck(
                SETTLE,
                cwd,
                variables=dict(SCENE_VARS, width=width, cycles=args.settle, equilibrate=0),
            ).check()
        states[width] = cwd / "settled.restart"
    with tempfile.TemporaryDirectory(prefix="bench-scaling-", dir=work) as tmp:
        tmp = Path(tmp)
        # the CPU time of a grain-step and of a ghost-step on one rank; 1 against 2 ranks
        timed = {}
        for r in range(args.rounds):
            plan = [
                ("one rank", args.large, 1, None),
                ("two ranks", args.large, 2, None),
                ("ghosts as deck", args.small, 1, None),
                ("ghosts widened", args.small, 1, args.wide_cutoff),
            ]
            for name, width, ranks, cutoff in plan if r % 2 == 0 else plan[::-1]:
                cwd = tmp / f"{name.replace(' ', '-')}-{r}"
                p = run(launcher, states[width], cwd, width, ranks, args.steps, cutoff=cutoff)
                timed.setdefault(name, []).append(p)
        for name, runs in timed.items():
            p = dict(runs[0], kind=name, cpu_rounds=[x["cpu"] for x in runs])
            p["cpu"] = statistics.median(p["cpu_rounds"])
            found["points"].append(dict(p, width=runs[0]["box"][0], ranks=len(p["owned"])))
        # set-up only: ghosts and owners on more ranks, LAMMPS's grid and 1D grids
        for width, ranks, grid in [
            (args.large, 8, None),
            (args.large, 32, None),
            (args.large, 32, (32, 1)),
            (args.small, 2, None),
            (args.small, 2, (2, 1)),
            (args.small, 16, (16, 1)),
            (args.small, 32, (32, 1)),
            (args.small, 64, (64, 1)),
        ]:
            cwd = tmp / f"setup-{width}-{ranks}-{'x'.join(map(str, grid or ('auto',)))}"
            p = run(launcher, states[width], cwd, width, ranks, 0, grid=grid)
            found["points"].append(dict(p, kind="set-up", width=width, ranks=ranks))
    return found


# ---------------------------------------------------------------------------------------------
# From the measurement to the model's inputs, its predictions and its check


def scene_from(found: dict) -> Scene:
    """The model's inputs from `measure`'s JSON: the scene and the grain-step from the one-rank
    run of the large width, the ghost-step from the two one-rank runs of the small width (the
    deck's ghosts and many more through comm_modify cutoff), the imbalance from the 1D grids."""
    by_kind = {p["kind"]: p for p in found["points"] if p["kind"] != "set-up"}
    one, deck, wide = by_kind["one rank"], by_kind["ghosts as deck"], by_kind["ghosts widened"]
    grains = sum(one["owned"])
    width = one["box"][0]
    per_ghost = (
        (wide["cpu"] - deck["cpu"]) / (wide["ghosts"][0] - deck["ghosts"][0]) / deck["steps"]
    )
    ghost_step = max(per_ghost, 0.0)
    grain_step = (one["cpu"] / one["steps"] - ghost_step * one["ghosts"][0]) / grains
    spreads = [
        (max(p["owned"]) / statistics.mean(p["owned"]) - 1) * math.sqrt(statistics.mean(p["owned"]))
        for p in found["points"]
        if p["grid"][1] == 1 and p["grid"][0] > 1
    ]
    return Scene(
        grains_per_width=grains / width,
        disks_per_width=(one["atoms"] - grains) / width,
        box_height=one["box"][1],
        heights=tuple(one["heights"][:: max(1, len(one["heights"]) // 400)]),
        cutoff=one["cutoff"],
        steps_per_build=one["steps"] / max(one["builds"], 1),
        steps_per_cycle=STEPS_PER_CYCLE,
        grain_step=grain_step,
        ghost_step=ghost_step,
        imbalance=statistics.median(spreads),
    )


RANKS = [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096]


def strong_rows(scene: Scene, grains: float, network: Network) -> list:
    """Per P: the 1D grid's step and its parts, and the efficiency on LAMMPS's own grid."""
    rows = []
    width = grains / scene.grains_per_width
    for p in RANKS:
        t = step_time(scene, grains, p, network)
        auto = lammps_grid(p, width, scene.box_height)
        rows.append(
            dict(
                t,
                ranks=p,
                efficiency=efficiency(scene, grains, p, network),
                auto_grid=auto,
                auto_efficiency=efficiency(scene, grains, p, network, auto),
            )
        )
    return rows


def weak_rows(scene: Scene, per_rank: float, network: Network) -> list:
    """Per P: a scene of per_rank grains per rank on a 1D grid, its efficiency against one rank
    with per_rank grains, and the bytes each rank holds for the whole scene."""
    one = step_time(scene, per_rank, 1, network)["total"]
    rows = []
    for p in RANKS:
        t = step_time(scene, per_rank * p, p, network)
        rows.append(
            dict(
                t,
                ranks=p,
                efficiency=one / t["total"],
                replicated=replicated_bytes(scene, per_rank * p),
            )
        )
    return rows


def half_point(rows: list) -> int:
    """The last P of the rows whose efficiency is at least 0.5 (0 if none)."""
    return max((r["ranks"] for r in rows if r["efficiency"] >= 0.5), default=0)


def check_rows(scene: Scene, found: dict) -> list:
    """The model against every measured run: the grid LAMMPS chose, the ghosts per rank (mean
    over ranks), the busiest rank's grains."""
    rows = []
    for p in found["points"]:
        if p["kind"].startswith("ghosts"):
            continue
        grains = sum(p["owned"])
        ranks = len(p["owned"])
        grid = tuple(p["grid"])
        load = rank_load(scene, grains, ranks, grid)
        rows.append(
            dict(
                kind=p["kind"],
                width=p["width"],
                ranks=ranks,
                grid=grid,
                predicted_grid=lammps_grid(ranks, p["box"][0], p["box"][1]),
                ghosts=p["ghosts"][0],
                # the mean over ranks is the busiest rank's only where every rank holds a column
                predicted_ghosts=load["ghosts"] if grid[1] == 1 else None,
                busiest=max(p["owned"]),
                predicted_busiest=load["owned"],
            )
        )
    return rows


def two_ranks(scene: Scene, found: dict) -> dict:
    """The timed runs' sections (% of the loop) on one and two ranks, and what the model gives
    for two ranks of one node: the efficiency and the share of the step outside the compute."""
    kinds = {p["kind"]: p for p in found["points"]}
    grains = sum(kinds["one rank"]["owned"])
    t = step_time(scene, grains, 2, NETWORKS["node"])
    return dict(
        one=kinds["one rank"]["sections"],
        two=kinds["two ranks"]["sections"],
        efficiency=efficiency(scene, grains, 2, NETWORKS["node"]),
        outside=(t["messages"] + t["reductions"]) / t["total"],
    )


def us(seconds: float) -> str:
    return f"{seconds * 1e6:.1f}"


def print_check(rows: list, timed: dict):
    print("the model against the measured runs (ghosts: mean per rank; busiest: its grains)")
    print(
        f"{'run':<10} {'width':>6} {'P':>3} {'grid':>6} {'model grid':>10} {'ghosts':>7} "
        f"{'model':>7} {'busiest':>8} {'model':>8}"
    )
    for r in rows:
        model_ghosts = "-" if r["predicted_ghosts"] is None else f"{r['predicted_ghosts']:.0f}"
        print(
            f"{r['kind']:<10} {r['width']:>6.0f} {r['ranks']:>3} {'x'.join(map(str, r['grid'])):>6} "
            f"{'x'.join(map(str, r['predicted_grid'])):>10} {r['ghosts']:>7.0f} {model_ghosts:>7} "
            f"{r['busiest']:>8} {r['predicted_busiest']:>8.0f}"
        )
    print(
        "timed runs, LAMMPS's sections in % of the loop: one rank "
        + ", ".join(f"{k} {v:.1f}" for k, v in timed["one"].items())
        + "; two ranks "
        + ", ".join(f"{k} {v:.1f}" for k, v in timed["two"].items())
    )
    print(
        f"the model for two ranks of one node: efficiency {timed['efficiency']:.3f}, messages "
        f"and reductions {100 * timed['outside']:.2f} % of the step (on a loaded machine the "
        "ranks wait for each other: compare with a quiet run)"
    )


def print_strong(scene: Scene, grains: float, network: Network):
    rows = strong_rows(scene, grains, network)
    width = grains / scene.grains_per_width
    print(
        f"strong scaling: {grains:.0f} grains, width {width:.0f}, 1D grid along x; "
        "step parts in microseconds of the busiest rank"
    )
    print(
        f"{'P':>5} {'sub width':>9} {'grains':>7} {'ghosts':>6} {'hops':>4} {'compute':>8} "
        f"{'ghost work':>10} {'messages':>8} {'reduce':>7} {'steps/s':>8} {'eff':>5}   "
        f"{'LAMMPS grid':>11} {'eff':>5}"
    )
    for r in rows:
        print(
            f"{r['ranks']:>5} {r['width']:>9.2f} {r['owned']:>7.0f} {r['ghosts']:>6.0f} "
            f"{r['hops']:>4} {us(r['compute']):>8} {us(r['ghost_work']):>10} {us(r['messages']):>8} "
            f"{us(r['reductions']):>7} {1 / r['total']:>8.0f} {r['efficiency']:>5.2f}   "
            f"{'x'.join(map(str, r['auto_grid'])):>11} {r['auto_efficiency']:>5.2f}"
        )
    last = half_point(rows)
    beyond = next((r for r in rows if r["ranks"] > last), None)
    print(f"at least 50 % efficient up to P = {last}", end="")
    if beyond:
        parts = {k: beyond[k] for k in ("ghost_work", "messages", "reductions")}
        print(
            f"; at P = {beyond['ranks']} the subdomain is {beyond['width']:.2f} wide "
            f"({beyond['width'] / scene.cutoff:.1f} ghost cutoffs), ghosts / grains = "
            f"{beyond['ghosts'] / beyond['owned']:.2f}, and the largest cost after the compute is "
            f"the {max(parts, key=parts.get)}"
        )
    else:
        print()


def print_weak(scene: Scene, per_rank: float, network: Network, memory: float):
    rows = weak_rows(scene, per_rank, network)
    print(
        f"weak scaling: {per_rank:.0f} grains per rank (subdomain width "
        f"{per_rank / scene.grains_per_width:.0f}), 1D grid along x"
    )
    print(f"{'P':>5} {'width':>9} {'grains':>10} {'steps/s':>8} {'eff':>5} {'replicated MB':>13}")
    for r in rows:
        print(
            f"{r['ranks']:>5} {r['width'] * r['ranks']:>9.0f} {per_rank * r['ranks']:>10.0f} "
            f"{1 / r['total']:>8.0f} {r['efficiency']:>5.2f} {r['replicated'] / 1e6:>13.1f}"
        )
    fits = [r["ranks"] for r in rows if r["replicated"] <= memory]
    print(
        f"the whole scene's replicated state fits {memory / 1e9:.1f} GB per rank up to "
        f"P = {max(fits) if fits else 0} of these"
    )


def positive(text: str) -> float:
    value = float(text)
    if not value > 0 or not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text} must be a positive number")
    return value


def positive_int(text: str) -> int:
    if not re.fullmatch(r"[0-9]+", text) or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text} must be a whole number of at least 1")
    return int(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    m = sub.add_parser("measure", help="run the scene here and write the model's inputs")
    m.add_argument("--out", type=Path, default=Path("runs/bench/scaling.json"))
    m.add_argument(
        "--work",
        type=Path,
        default=Path("runs/bench/scaling"),
        help="where the settled states are kept (and reused by the next measurement)",
    )
    m.add_argument("--settle", type=positive_int, default=10, help="cycles to settle each width")
    m.add_argument("--steps", type=positive_int, default=2000, help="steps of each timed run")
    m.add_argument("--rounds", type=positive_int, default=2, help="rounds of the timed runs")
    m.add_argument("--small", type=positive, default=90, help="the small width (ghost points)")
    m.add_argument("--large", type=positive, default=1440, help="the large width (timed runs)")
    m.add_argument(
        "--wide-cutoff",
        type=positive,
        default=36.0,
        help="comm_modify cutoff of the run that times many ghosts on one rank",
    )
    pr = sub.add_parser("predict", help="strong and weak scaling from a measurement")
    pr.add_argument("--from", dest="source", type=Path, default=Path("runs/bench/scaling.json"))
    pr.add_argument("--network", choices=sorted(NETWORKS), default="infiniband")
    pr.add_argument("--latency", type=positive, help="seconds per message (overrides --network)")
    pr.add_argument("--bandwidth", type=positive, help="bytes/s (overrides --network)")
    pr.add_argument("--grains", type=positive, help="the strong-scaling scene (default: measured)")
    pr.add_argument("--per-rank", type=positive, nargs="+", default=[23040.0, 2880.0])
    pr.add_argument("--memory", type=positive, default=2e9, help="bytes per rank (weak scaling)")
    args = ap.parse_args()

    if args.command == "measure":
        if args.wide_cutoff >= args.small / 2:
            ap.error(f"--wide-cutoff {args.wide_cutoff} must be below half of --small {args.small}")
        found = measure(args)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(found, indent=1) + "\n")
        print(f"wrote {args.out}")
    elif not args.source.is_file():
        sys.exit(f"--from {args.source}: no such file (write it with `measure`)")
    else:
        found = json.loads(args.source.read_text())
    scene = scene_from(found)
    print(
        f"measured: {scene.grains_per_width:.1f} grains per unit width, ghost cutoff "
        f"{scene.cutoff:.4f}, {scene.steps_per_build:.1f} steps per list build, "
        f"{scene.grain_step * 1e9:.1f} ns of CPU per grain-step and {scene.ghost_step * 1e9:.1f} ns "
        f"per ghost-step on one rank, imbalance {scene.imbalance:.2f} / sqrt(grains per rank)"
    )
    print_check(check_rows(scene, found), two_ranks(scene, found))
    if args.command == "measure":
        return
    net = NETWORKS[args.network]
    if args.latency or args.bandwidth:
        net = Network(args.latency or net.latency, args.bandwidth or net.bandwidth, "given")
    print(f"network: latency {net.latency:.2g} s, bandwidth {net.bandwidth:.3g} B/s ({net.what})")
    one = next(p for p in found["points"] if p["kind"] == "one rank")
    print_strong(scene, args.grains or sum(one["owned"]), net)
    for per_rank in args.per_rank:
        print_weak(scene, per_rank, net, args.memory)


if __name__ == "__main__":
    main()

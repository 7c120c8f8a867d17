# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""fix flow/strata: as the deck runs it, against an independent post-processing of a per-step,
full-precision dump of the same run (levels at base minima, per-level means, blocks, standard
errors); the overall flow against the grains' net unwrapped displacement (exact velocity-Verlet
identity); results on 1 and 2 MPI ranks; restart continuation, and restart data of another
layout refused, on every host; a summary that is valid JSON with exact numbers for any meta
value; and its bad arguments."""

import math
import struct

import numpy as np
import pytest
from lammps.formats import AvgChunkFile

from analysis import engines, lammps_files, parameters, results
from analysis.results import Summary
from tests.support import decks, hosts, scene
from tests.support.decks import HEADER_2D, LOAD_STYLES, ONE_GRAIN
from tests.support.scene import DUMPS, LAMMPS_ENGINES, SHORT

RTOL = 1e-9  # summary.json and strata.dat print 12 significant digits


def close(a, b, rtol=RTOL, atol=1e-12):
    return np.allclose(
        np.asarray(a, float), np.asarray(b, float), rtol=rtol, atol=atol, equal_nan=True
    )


def check_against_postprocessing(summ, steps, g, v, L):
    """Compares summary.json with scene.postprocess() of the dumped grains."""
    N, nl, dz = summ["steps_per_cycle"], summ["parameters"]["nlevels"], v["dz"]
    pp = scene.postprocess(
        steps, g["y"], g["vx"], N, v["equilibrate"], v["cycles"], v["blocks"], dz, nl
    )
    assert summ["grains"] == g["vx"].shape[1]
    assert summ["blocks_done"] == v["blocks"]
    assert summ["block_cycles"] == (v["cycles"] - v["equilibrate"]) // v["blocks"]
    assert close(summ["overall"]["block_values"], pp["overall"])
    mean, err = scene.block_stat(pp["overall"])
    assert close(summ["overall"]["v"], mean) and close(summ["overall"]["err"], err)
    assert len(summ["levels"]) == nl
    used = 0
    for l, lev in enumerate(summ["levels"]):
        assert lev["level"] == l and close(lev["z"], (l + 0.5) * dz)
        count = pp["ncount"][:, l].mean()
        assert close(lev["count"], count), f"level {l} count"
        assert close(lev["density"], count / (L * dz)), f"level {l} density"
        values = pp["v"][:, l][~np.isnan(pp["v"][:, l])]
        assert lev["blocks_used"] == len(values), f"level {l} blocks_used"
        if len(values) == 0:
            assert lev["v"] is None and lev["err"] is None
            continue
        used += 1
        m, e = scene.block_stat(values)
        assert close(lev["v"], m), f"level {l}: fix {lev['v']} vs post-processing {m}"
        assert close(lev["err"], e), f"level {l} err"
    assert summ["levels_used"] == used
    assert close(summ["above_fraction"], pp["above"] / pp["count"])
    return pp


def test_fix_matches_postprocessing(short_run):
    steps, g = short_run.grains
    v = dict(SHORT, dz=1.2)
    summ = short_run.summary
    assert summ["steps_per_cycle"] == 400
    pp = check_against_postprocessing(summ, steps, g, v, SHORT["width"])
    # the scene must exercise what is compared: several occupied levels, one of them empty in
    # some block (blocks_used < blocks)
    assert summ["levels_used"] >= 4
    assert any(0 < lev["blocks_used"] < SHORT["blocks"] for lev in summ["levels"])
    assert np.abs(pp["overall"]).max() > 1e-3


def cycle_sums(steps, y, vx, N, cycles, dz, nlevels):
    """The series of docs/fix_flow_strata.md redone from a per-step dump: per cycle k (from step 0,
    equilibration included) sum vx and count over the grains and the steps k N + 1 .. (k+1) N,
    then per level (assigned at step k N) sum vx and count, then the count above the top level."""
    assert np.array_equal(steps, np.arange(cycles * N + 1)), "need every step from 0"
    rows = []
    for k in range(cycles):
        level = np.floor(y[k * N] / dz)
        level = np.where(level >= 0, level, 0).astype(int)
        v = vx[k * N + 1 : (k + 1) * N + 1]
        row = [v.sum(), v.size]
        for l in range(nlevels):
            row += [v[:, level == l].sum(), (level == l).sum() * N]
        rows.append(row + [(level >= nlevels).sum() * N])
    return np.array(rows)


def test_series_matches_postprocessing(short_run):
    """series.npy: NumPy 1.0, '<f8', one row per cycle from step 0 (the equilibration's too), the
    columns the summary names, the sums of the dump's velocities; each block's value is
    sum(sum_vx)/sum(count) over its cycles."""
    steps, g = short_run.grains
    summ = results.Summary.load(short_run.cwd)
    nl, C, E = summ.data["parameters"]["nlevels"], SHORT["cycles"], SHORT["equilibrate"]
    raw = (short_run.cwd / "series.npy").read_bytes()
    assert raw[:8] == b"\x93NUMPY\x01\x00" and (10 + raw[8] + 256 * raw[9]) % 64 == 0
    table = np.load(short_run.cwd / "series.npy")
    assert table.dtype == np.dtype("<f8") and table.flags["C_CONTIGUOUS"]
    columns = ["sum_vx", "count"] + [f"{w}_{l}" for l in range(nl) for w in ("sum_vx", "count")]
    assert summ.data["series"] == {
        "file": "series.npy",
        "columns": columns + ["count_above"],
        "cycles": C,
    }
    assert summ.cycles_done == C and table.shape == (C, 2 * nl + 3)
    expected = cycle_sums(steps, g["y"], g["vx"], short_run.N, C, 1.2, nl)
    assert close(table, expected, rtol=1e-11, atol=1e-9)
    series = summ.series()
    per = (C - E) // SHORT["blocks"]
    for b, value in enumerate(summ.block_values):
        cycles = slice(E + b * per, E + (b + 1) * per)
        assert value == pytest.approx(
            series["sum_vx"][cycles].sum() / series["count"][cycles].sum(), rel=1e-14
        )
    # the level columns add up to the grains' steps, above the top level included
    counts = table[:, 3 : 2 * nl + 2 : 2].sum(axis=1) + table[:, -1]
    assert np.array_equal(counts, table[:, 1])


def test_block_file_matches_postprocessing(short_run):
    steps, g = short_run.grains
    N = short_run.N
    E, C, B = SHORT["equilibrate"], SHORT["cycles"], SHORT["blocks"]
    nl = short_run.summary["parameters"]["nlevels"]
    pp = scene.postprocess(steps, g["y"], g["vx"], N, E, C, B, 1.2, nl)
    f = AvgChunkFile(str(short_run.cwd / "strata.dat"))
    assert f.fix_name == "strata" and f.group_name == "grains"
    per = (C - E) // B
    assert f.timesteps == [(E + (b + 1) * per) * N for b in range(B)]
    assert len(f.chunks) == nl
    for l, ch in enumerate(f.chunks):
        assert close([c[0] for c in ch["coord"]], [(l + 0.5) * 1.2] * B)
        assert close(ch["ncount"], pp["ncount"][:, l])
        assert close(ch["vx"], np.nan_to_num(pp["v"][:, l]))  # empty level written as 0
        assert close(ch["density"], pp["ncount"][:, l] / (SHORT["width"] * 1.2))
    assert close(f.total_count, pp["ncount"].sum(axis=1))


def test_overall_flow_equals_net_displacement(short_run):
    """Velocity Verlet, x_{n+1} = x_n + dt v_n + dt^2 a_n/2 and v_{n+1} = v_n + dt (a_n +
    a_{n+1})/2, sums exactly (trapezoid rule) to
        dt sum_{n=n0+1}^{n1} v_n = X(n1) - X(n0) + dt/2 (v_n1 - v_n0) + dt^2/4 (a_n1 - a_n0).
    So each block's flow equals the net unwrapped displacement of the grains / (N_grains T) up
    to boundary terms only; with them included the agreement is to round-off (asserted 1e-9
    relative). Without them the difference is bounded by sum (dt/2 |dv| + dt^2/4 |da|)/(N T)
    (asserted, and that bound is small against the flow)."""
    steps, g = short_run.grains
    N, dt = short_run.N, 1.0 / (0.5 * short_run.N)
    E, C, B = SHORT["equilibrate"], SHORT["cycles"], SHORT["blocks"]
    per = (C - E) // B
    ng = g["vx"].shape[1]
    a = g["fx"] / g["mass"]
    blocks = short_run.summary["overall"]["block_values"]
    for b in range(B):
        n0, n1 = (E + b * per) * N, (E + (b + 1) * per) * N
        T = (n1 - n0) * dt
        disp = g["xu"][n1] - g["xu"][n0]
        boundary = dt / 2 * (g["vx"][n1] - g["vx"][n0]) + dt * dt / 4 * (a[n1] - a[n0])
        exact = (disp + boundary).sum() / (ng * T)
        assert exact == pytest.approx(blocks[b], rel=1e-9, abs=1e-12)
        naive = disp.sum() / (ng * T)
        bound = (
            dt / 2 * np.abs(g["vx"][n1] - g["vx"][n0]) + dt * dt / 4 * np.abs(a[n1] - a[n0])
        ).sum() / (ng * T)
        assert abs(naive - blocks[b]) <= bound + 1e-12
        assert bound < 0.05 * max(abs(blocks[b]), 0.02)
    # the sum of v itself, from the dump, over all measured steps
    v_all = g["vx"][E * N + 1 : C * N + 1].mean()
    assert v_all == pytest.approx(np.mean(blocks), rel=1e-9)


def test_progress_columns(short_run):
    """thermo columns v_flow (f_strata[4], running mean flow) and v_blocks_done (f_strata[3])."""
    last = {k: v[-1] for k, v in lammps_files.read_thermo(short_run.cwd / "log.lammps").items()}
    steps, g = short_run.grains
    N, E, C = short_run.N, SHORT["equilibrate"], SHORT["cycles"]
    assert last["Step"] == C * N and last["v_blocks_done"] == SHORT["blocks"]
    assert last["v_flow"] == pytest.approx(g["vx"][E * N + 1 : C * N + 1].mean(), rel=1e-6)
    assert (
        f"overall flow = {short_run.summary['overall']['v']:.5f} +- "
        f"{short_run.summary['overall']['err']:.5f}"
    ) in short_run.result.stdout


def test_strata_no_keeps_the_overall_flow(short_run, tmp_path):
    """The fix only measures: with strata no the trajectory, and so the overall block values,
    are the same; no levels and no block file."""
    scene.run_scene(tmp_path, **dict(SHORT, strata="no")).check()
    summ = scene.summary(tmp_path)
    assert summ["overall"]["block_values"] == short_run.summary["overall"]["block_values"]
    assert summ["levels"] == [] and summ["levels_used"] == 0
    assert not (tmp_path / "strata.dat").exists()
    assert summ["series"]["columns"] == ["sum_vx", "count"]
    mine, theirs = np.load(tmp_path / "series.npy"), np.load(short_run.cwd / "series.npy")
    assert np.array_equal(mine, theirs[:, :2])


def test_levels_above_nlevels_and_other_dz(tmp_path):
    """nlevels 4 with dz 0.7 (top of the reported range z = 2.8): grains higher up count in
    the overall flow and in above_fraction, not in any level."""
    v = dict(s=10, h=2, width=30, cycles=4, equilibrate=1, blocks=3, dz=0.7, nlevels=4)
    res = scene.run_scene(tmp_path, scene.deck_text(DUMPS), **v)
    assert res.returncode == 0, "-var nlevels 4 fails:\n" + res.output[-1500:]
    summ = scene.summary(tmp_path)
    assert summ["parameters"]["nlevels"] == 4 and len(summ["levels"]) == 4
    steps, g = lammps_files.read_dump_frames(tmp_path / "grains.dump")
    check_against_postprocessing(summ, steps, g, v, 30)
    assert summ["above_fraction"] > 0.1


# ---------------------------------------------------------------------------------------------
# MPI

MPI_SCENE = dict(s=20, h=2, width=60, cycles=4, equilibrate=0, blocks=4)


def test_one_and_two_ranks_agree_on_a_short_run(tmp_path):
    """Over 4 cycles the 1- and 2-rank trajectories differ only by round-off (~1e-10 in the
    block values measured), so every block value, level mean and count must agree closely. The
    box (60 x 35) splits 2 x 1 at x = 30; grains cross between ranks within a cycle, so their
    levels must travel with them."""
    track = (
        "dump cross grains custom 20 ${out}/cross.dump id x\n"
        "dump_modify cross sort id format float %.17g\n"
    )
    one = scene.run_scene(tmp_path / "np1", scene.deck_text(track), **MPI_SCENE).check()
    two = scene.run_scene(tmp_path / "np2", np=2, **MPI_SCENE).check()
    assert "1 by 1 by 1 MPI processor grid" in one.stdout
    assert "2 by 1 by 1 MPI processor grid" in two.stdout
    steps, c = lammps_files.read_dump_frames(tmp_path / "np1" / "cross.dump")
    side = c["x"] < 30.0
    N = parameters.steps_per_cycle(0.5, scene.DEFAULTS["dt"])
    crossings = 0
    for k in range(MPI_SCENE["cycles"]):
        frames = (steps >= k * N) & (steps <= (k + 1) * N)
        crossings += np.any(side[frames] != side[steps == k * N], axis=0).sum()
    assert crossings >= 5, "no grain changes rank within a cycle: the test proves nothing"
    a, b = scene.summary(tmp_path / "np1"), scene.summary(tmp_path / "np2")
    assert np.allclose(
        a["overall"]["block_values"], b["overall"]["block_values"], rtol=0, atol=1e-7
    )
    for la, lb in zip(a["levels"], b["levels"]):
        assert la["count"] == lb["count"] and la["blocks_used"] == lb["blocks_used"]
        if la["v"] is not None:
            assert close(la["v"], lb["v"], rtol=0, atol=1e-7)
            assert close(la["err"], lb["err"], rtol=0, atol=1e-7)
    fa = AvgChunkFile(str(tmp_path / "np1" / "strata.dat"))
    fb = AvgChunkFile(str(tmp_path / "np2" / "strata.dat"))
    for ca, cb in zip(fa.chunks, fb.chunks):
        assert ca["ncount"] == cb["ncount"]
    # the series: every count the same (levels travel with their grains), the sums to round-off
    sa, sb = np.load(tmp_path / "np1" / "series.npy"), np.load(tmp_path / "np2" / "series.npy")
    assert sa.shape == sb.shape == (MPI_SCENE["cycles"], 2 * len(a["levels"]) + 3)
    counts = [1] + list(range(3, sa.shape[1], 2)) + [sa.shape[1] - 1]
    assert np.array_equal(sa[:, counts], sb[:, counts])
    assert np.allclose(sa, sb, rtol=0, atol=1e-7 * np.abs(sa).max())


def test_one_and_two_ranks_agree_statistically(tmp_path):
    """60 cycles: the trajectories have decorrelated (chaos), the statistics must not: per-level
    mean velocities within 4 combined block errors, per-level counts likewise (errors of the
    per-block counts from strata.dat), overall flow likewise."""
    v = dict(s=10, h=2, width=60, cycles=60, equilibrate=10, blocks=10)
    scene.run_scene(tmp_path / "np1", **v).check()
    scene.run_scene(tmp_path / "np2", np=2, **v).check()
    a, b = scene.summary(tmp_path / "np1"), scene.summary(tmp_path / "np2")
    oa, ob = a["overall"], b["overall"]
    assert oa["block_values"] != ob["block_values"], "identical: not a statistical test"
    assert abs(oa["v"] - ob["v"]) < 4 * math.hypot(oa["err"], ob["err"])
    fa = AvgChunkFile(str(tmp_path / "np1" / "strata.dat"))
    fb = AvgChunkFile(str(tmp_path / "np2" / "strata.dat"))
    compared = 0
    for la, lb, ca, cb in zip(a["levels"], b["levels"], fa.chunks, fb.chunks):
        na, ea = scene.block_stat(ca["ncount"])
        nb, eb = scene.block_stat(cb["ncount"])
        assert abs(na - nb) <= 4 * math.hypot(ea, eb) + 1e-9, f"level {la['level']} count"
        if la["blocks_used"] == lb["blocks_used"] == 10 and min(la["count"], lb["count"]) > 2:
            compared += 1
            assert abs(la["v"] - lb["v"]) < 4 * math.hypot(la["err"], lb["err"]), la["level"]
    assert compared >= 4


# ---------------------------------------------------------------------------------------------
# restart

# blocks of 2 cycles (steps 800-1600, 1600-2400), a restart file every cycle
RESTART_SCENE = dict(
    s=10, h=2, width=30, cycles=6, equilibrate=2, blocks=2, restart_every=1, restarts="all"
)
SPLITS = {"block_end": 1600, "mid_block": 2000}


@pytest.fixture(scope="module")
def restart_runs(tmp_path_factory):
    """unsplit: the deck as is. split_<step>: the same in one process, its run cut in two at
    that step. The restart file the unsplit run wrote at that step is what a first run stopped
    there would leave."""
    root = tmp_path_factory.mktemp("restart")
    scene.run_scene(root / "unsplit", **RESTART_SCENE).check()
    for step in SPLITS.values():
        scene.run_scene(
            root / f"split_{step}", scene.deck_text(f"run {step}\n"), **RESTART_SCENE
        ).check()
    return root


def resume(root, step, name, np_=1):
    return scene.run_scene(
        root / name,
        np=np_,
        resume="yes",
        restart_file=str(root / "unsplit" / f"restart.{step}"),
        **RESTART_SCENE,
    )


def test_restart_every_cycle(restart_runs):
    names = {p.name for p in (restart_runs / "unsplit").glob("restart.*")}
    assert {f"restart.{s}" for s in (1200, 1600, 2000, 2400)} <= names


@pytest.mark.parametrize("where", list(SPLITS))
def test_resumed_run_continues_exactly(restart_runs, where):
    """The resumed run must reproduce, to round-off, the run that was split at the same step in
    one process. (Not the unsplit run: LAMMPS recomputes the forces at the set-up of every run
    with the full-step velocities where the running integrator used half-step ones; with the
    velocity-dependent damping that is a ~5e-4 velocity kick at that step in this scene, which
    the chaotic dynamics amplifies to ~1e-3 .. 3e-2 relative changes of the later block values.
    That is a property of every run boundary, restart or not.) The blocks finished before the
    restart are restored exactly. Mid-block, the partial sums come from the restart file and
    the levels of the current cycle from its per-atom data: the block's level counts equal the
    unsplit run's."""
    step = SPLITS[where]
    res = resume(restart_runs, step, f"resumed_{step}")
    assert res.returncode == 0, "resumed run failed:\n" + res.output[-1500:]
    r = scene.summary(restart_runs / f"resumed_{step}")
    s = scene.summary(restart_runs / f"split_{step}")
    u = scene.summary(restart_runs / "unsplit")
    assert r["blocks_done"] == RESTART_SCENE["blocks"]
    assert r["overall"]["block_values"][0] == u["overall"]["block_values"][0]
    assert close(r["overall"]["block_values"], s["overall"]["block_values"], rtol=1e-11)
    for lr, ls in zip(r["levels"], s["levels"]):
        assert lr["count"] == pytest.approx(ls["count"], rel=1e-12)
        assert lr["blocks_used"] == ls["blocks_used"]
        if lr["v"] is not None:
            assert close(lr["v"], ls["v"], rtol=1e-11) and close(lr["err"], ls["err"], rtol=1e-9)
    fr = AvgChunkFile(str(restart_runs / f"resumed_{step}" / "strata.dat"))
    fu = AvgChunkFile(str(restart_runs / "unsplit" / "strata.dat"))
    assert fr.timesteps == fu.timesteps
    for cr, cu in zip(fr.chunks, fu.chunks):
        assert cr["ncount"][0] == cu["ncount"][0] and cr["vx"][0] == cu["vx"][0]
        if where == "mid_block":
            assert cr["ncount"][1] == cu["ncount"][1]
    assert r["parameters"] == u["parameters"]


def test_resumed_mid_block_on_two_ranks(restart_runs):
    """The serial restart file resumed on 2 ranks, mid-block: the partial sums and per-atom
    levels are distributed correctly (agreement with the serial split run to the 1-vs-2-rank
    round-off)."""
    step = SPLITS["mid_block"]
    res = resume(restart_runs, step, "resumed_np2", np_=2)
    assert res.returncode == 0, "resumed run failed:\n" + res.output[-1500:]
    assert "2 by 1 by 1" in res.stdout or "1 by 2 by 1" in res.stdout
    r = scene.summary(restart_runs / "resumed_np2")
    s = scene.summary(restart_runs / f"split_{step}")
    assert np.allclose(
        r["overall"]["block_values"], s["overall"]["block_values"], rtol=0, atol=1e-7
    )
    for lr, ls in zip(r["levels"], s["levels"]):
        assert lr["count"] == pytest.approx(ls["count"], rel=1e-12)


def test_resumed_summary_keeps_the_parameters_symmetric_base(tmp_path):
    """A resumed run records the parameters of the scene it continues: for base symmetric the
    profile has gentle = 0.5, also when the scene comes from a restart file."""
    v = dict(
        s=10, h=1, width=30, cycles=2, equilibrate=0, blocks=2, base="symmetric", restarts="all"
    )
    scene.run_scene(tmp_path / "first", **v).check()
    assert scene.summary(tmp_path / "first")["parameters"]["gentle"] == 0.5
    res = scene.run_scene(
        tmp_path / "resumed",
        resume="yes",
        restart_file=str(tmp_path / "first" / "restart.400"),
        **v,
    )
    assert res.returncode == 0, "resumed run failed:\n" + res.output[-1500:]
    assert (
        scene.summary(tmp_path / "resumed")["parameters"]
        == scene.summary(tmp_path / "first")["parameters"]
    )


def test_split_run_differs_from_unsplit_only_after_the_split(restart_runs):
    u = scene.summary(restart_runs / "unsplit")
    s = scene.summary(restart_runs / f"split_{SPLITS['block_end']}")
    assert u["overall"]["block_values"][0] == s["overall"]["block_values"][0]


# ---------------------------------------------------------------------------------------------
# restart data: read back in the layout it was written in, or refused by name

FLOW_FIXES = (
    "thermo_style custom step\nfix nve all nve\nfix two all enforce2d\n"
    "fix flow all flow/strata 10 0.0 1.0 2 equilibrate 0 cycles 4 blocks 2 "
    "summary summary.json meta f 0.5\n"
)
RESUME = (
    LOAD_STYLES + "read_restart ../a/state.restart\ncomm_modify vel yes\n" + FLOW_FIXES + "run 20\n"
)
FORMAT_MARK = -4.0  # the first double of the fix's restart data (format 4)


@pytest.fixture
def flow_restart(lammps, tmp_path, engine):
    lammps(
        HEADER_2D + ONE_GRAIN + FLOW_FIXES + "run 20\nwrite_restart state.restart\n",
        name="a",
        engine=engine,
        variables={"newton": "on"},
    ).check()
    return tmp_path / "a" / "state.restart"


@pytest.mark.parametrize("engine", hosts.MODES)
def test_flow_strata_restart_continues_the_run(lammps, tmp_path, flow_restart, engine):
    first = Summary.load(tmp_path / "a")
    assert first.blocks_done == 1 and first.data["step"] == 20
    lammps(RESUME, name="b", engine=engine).check()
    resumed = Summary.load(tmp_path / "b")
    assert resumed.finished and resumed.blocks_done == 2
    assert resumed.block_values[0] == first.block_values[0]
    assert resumed.data["resumed_from_run"] == first.run_id
    assert (resumed.data["first_step"], resumed.data["step"], resumed.steps_done) == (20, 40, 20)


@pytest.mark.parametrize("engine", hosts.MODES)
@pytest.mark.parametrize(
    "mark, words",
    [
        (-5.0, "format 5, but this version"),
        (-3.0, "format 3, but this version"),
        (-2.0, "format 2, but this version"),
        (10.0, "older fix flow/strata"),
    ],
)
def test_flow_strata_restart_of_another_layout_is_refused(
    lammps, tmp_path, flow_restart, engine, mark, words
):
    """A file of another layout (a later format, format 3 of the version before the depths,
    format 2 of the version before the series, or format 1 that began with N = 10) stops the continued run with an error that says so, before
    it writes anything."""
    data = flow_restart.read_bytes()
    written = struct.pack("<dd", FORMAT_MARK, 10.0)
    assert data.count(written) == 1
    flow_restart.write_bytes(data.replace(written, struct.pack("<dd", mark, 10.0)))
    res = lammps(RESUME, name="b", engine=engine)
    assert res.returncode != 0
    error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
    assert "fix flow/strata" in error and words in error and "start a new run" in error, error
    assert not (tmp_path / "b" / "summary.json").exists()


# ---------------------------------------------------------------------------------------------
# summary.json: valid for any text, numbers exact

AWKWARD = ["tab\there", 'quote"back\\slash', "ctrl\x01"]
# LAMMPS mangles non-ASCII characters of input lines, not those of -var values
NON_ASCII = "caf\u00e9_\u03c3_\U0001F600"
META_FIX = (
    "fix flow grains flow/strata 10 0.0 1.0 2 equilibrate 0 cycles 2 blocks 1 &\n"
    "    summary summary.json meta {meta}"
)


@pytest.mark.parametrize("engine", LAMMPS_ENGINES)
def test_summary_json_is_valid_for_any_meta_value(engine, tmp_path):
    scene.needs(engine)
    meta = " ".join(f"k{i} '{v}'" if '"' in v else f'k{i} "{v}"' for i, v in enumerate(AWKWARD))
    meta += " note ${note}"
    # a byte that is not UTF-8, a 17-digit number, and words that only look like numbers
    meta += ' bad "x\udcffy" exact 0.10000000000000001 big 1e400 hex 0x10 octal 007'
    deck = decks.one_grain_deck(META_FIX.format(meta=meta) + "\n")
    (tmp_path / "in.deck").write_bytes(deck.encode("utf-8", "surrogateescape"))
    # the log echoes the raw byte: read it leniently
    proc = engines.execute(
        engines.get(engine).command()
        + ["-in", "in.deck", "-log", "none", "-var", "note", NON_ASCII],
        tmp_path,
        timeout=120,
    )
    output = proc.output
    assert proc.returncode == 0, output[-1500:]
    p = scene.summary(tmp_path / "summary.json")["parameters"]
    assert [p[f"k{i}"] for i in range(len(AWKWARD))] == AWKWARD, output[-500:]
    assert p["note"] == NON_ASCII and p["bad"] == "x\ufffdy"
    assert p["exact"] == 0.1 and p["big"] == "1e400" and p["hex"] == "0x10" and p["octal"] == "007"


# ---------------------------------------------------------------------------------------------
# bad arguments: an ERROR naming the argument, its value and what is allowed, before any output

# the fix's arguments after 'flow/strata': good ones, and each bad one with what its ERROR says
GOOD = "10 0.0 1.0 2 summary s.json equilibrate 0 cycles 2 blocks 1"
BAD_ARGUMENTS = {
    "too few": (
        "10 0.0 1.0",
        "Illegal fix flow/strata command: expected fix ID group flow/strata N",
    ),
    "N": (
        "0 0.0 1.0 2 summary s.json",
        "N (steps per base cycle) = 0 is not allowed; it must be an integer in [1, 1000000000]",
    ),
    "y0": ("10 nan 1.0 2 summary s.json", "y0 = nan is not allowed; it must be a finite number"),
    "dz": (
        "10 0.0 0 2 summary s.json",
        "dz (level thickness) = 0 is not allowed; it must be a finite number in (0, inf)",
    ),
    "nlevels": (
        "10 0.0 1.0 0 summary s.json",
        "nlevels = 0 is not allowed; it must be an integer in [1, 100000]",
    ),
    "cycles": (
        "10 0.0 1.0 2 summary s.json cycles 0",
        "cycles = 0 is not allowed; it must be an integer in [1, 100000000]",
    ),
    "equilibrate": (
        "10 0.0 1.0 2 summary s.json cycles 2 equilibrate 2",
        "equilibrate = 2 must be smaller than cycles = 2",
    ),
    "blocks": (
        "10 0.0 1.0 2 summary s.json cycles 5 equilibrate 0 blocks 2",
        "blocks = 2 does not divide the 5 measured cycles",
    ),
    "strata": (
        "10 0.0 1.0 2 summary s.json strata maybe",
        "strata = maybe is not allowed; it must be yes or no",
    ),
    "file without strata": (
        GOOD + " strata no file b.dat",
        "'file' writes per-level records and needs 'strata yes'",
    ),
    "keyword without value": ("10 0.0 1.0 2 summary s.json cycles", "keyword cycles needs a value"),
    "unknown keyword": ("10 0.0 1.0 2 summary s.json every 5", "unknown keyword every"),
    "meta pairs": (GOOD + " meta f", "meta needs key value pairs up to the end of the command"),
    "hexadecimal N": ("0x10 0.0 1.0 2 summary s.json", "N (steps per base cycle) = 0x10 is not"),
    "N with a fraction": ("10.0 0.0 1.0 2 summary s.json", "N (steps per base cycle) = 10.0 is"),
    "a variable not defined": ("v_nothing 0.0 1.0 2 summary s.json", "v_nothing names variable"),
    "parameters not defined": (GOOD + " parameters nothing", "parameters names nothing, which"),
    "clean without directory": (GOOD + " clean restart.*", "'clean' removes an earlier run's"),
    "heartbeat": (GOOD + " heartbeat 0", "heartbeat (seconds) = 0 is not allowed"),
}


def flow_deck(args, group="grains"):
    """One grain under the fix 'flow/strata ARGS' on a group (grains, or none: empty)."""
    fix = f"group none empty\nfix flow {group} flow/strata {args}"
    return decks.one_grain_deck(fix + "\n")


def assert_refused(res, message):
    """Stopped with the fix's ERROR, before the run's end and before any summary."""
    assert res.returncode != 0
    error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
    assert "fix flow/strata" in error and message in error, error
    assert "AFTER THE RUN" not in res.stdout and not (res.cwd / "s.json").exists()


@pytest.mark.parametrize("case", list(BAD_ARGUMENTS))
def test_bad_arguments(lammps, case):
    args, message = BAD_ARGUMENTS[case]
    assert_refused(lammps(flow_deck(args)), message)


def test_group_without_atoms_is_refused(lammps):
    assert_refused(lammps(flow_deck(GOOD, group="none")), "group none has no atoms")


def test_good_arguments_run(lammps, tmp_path):
    """The deck of the refusals above with good arguments runs to its end and writes the
    summary: the refusals come from the arguments."""
    res = lammps(flow_deck(GOOD)).check()
    assert "AFTER THE RUN" in res.stdout
    assert scene.summary(tmp_path / "run" / "s.json")["finished"] is True


def test_values_come_from_deck_variables(lammps, tmp_path):
    """v_NAME is the deck variable's value, so that a deck passes its values without a $
    substitution (LAMMPS echoes a line once more for each); parameters NAME ... records deck
    variables by name, an integer (007, +3) as the JSON number it is."""
    fix = (
        "variable n index 10\nvariable c index 2\nvariable s index 007\nvariable k index +3\n"
        "variable w index 0.50\nvariable label index sawtooth\n"
        "fix flow grains flow/strata v_n 0.0 1.0 2 equilibrate 0 cycles v_c blocks 1 "
        "summary s.json parameters s k w label"
    )
    res = lammps(decks.one_grain_deck(fix + "\n")).check()
    assert "AFTER THE RUN" in res.stdout
    summ = scene.summary(tmp_path / "run" / "s.json")
    assert summ["steps_per_cycle"] == 10 and summ["cycles"] == 2
    p = summ["parameters"]
    assert (p["s"], p["k"], p["w"], p["label"]) == (7, 3, 0.5, "sawtooth"), p
    assert type(p["s"]) is int and type(p["k"]) is int

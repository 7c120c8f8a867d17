# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The stability suite (python3 -m analysis stability, analysis/stability/).

One quick run of the suite through its command line (`--quick`: the paper scene, gamma_n = 500
as a scene and as two isolated contacts, damping off, an impact at v = 10) feeds most checks;
the expected values come from physics, not from the suite's own output:

1. a deliberately unstable run (gamma_n dt / m_eff ~ 55, far beyond 2; dt = 0.04 on the paper
   scene) stops with a non-zero exit and an ERROR line, leaves no summary.json claiming
   success, and the suite reports it unstable;
2. explicit normal damping taken at the half-step velocity multiplies a contact's relative
   velocity by (1 - gamma_n dt / m_eff) per step: an isolated contact is stable exactly for
   gamma_n dt / m_eff < 2 (the LJ stiffness moves it by 0.1 % at gamma_n = 500), and the scene,
   where grains touch several neighbours, somewhat below it;
3. with every dissipative term off, velocity Verlet conserves a shadow Hamiltonian: the energy
   error scales as dt^2 below the stability limit;
4. bad command-line input exits with status 2 and a message naming the argument.
"""

import csv
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from analysis import engines
from analysis.results import Summary
from analysis.stability import cases as stc
from analysis.stability.families.creep import M_EFF_PAIR, Creep, creep_bodies
from analysis.stability.families.scene import Scene
from analysis.stability.report import CSV_FIELDS, summary_rows
from analysis.stability.search import run_case

GAMMA_N = 500.0
LAUNCHER = engines.get("launcher")


def cli(*args, timeout=900):
    return subprocess.run(
        [sys.executable, "-m", "analysis", "stability", *args],
        cwd=engines.REPO,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """The suite's --quick run through the command line: summary.json by case, and the dir."""
    out = tmp_path_factory.mktemp("stability_quick")
    res = cli("--quick", "--out", str(out))
    print(res.stdout[-4000:])
    assert (
        res.returncode == 0
    ), f"stability --quick failed ({res.returncode}):\n{res.stderr[-3000:]}"
    data = json.loads((out / "summary.json").read_text())
    return {c["name"]: c for c in data["cases"]}, out, res.stdout


def stable_points(case):
    return [p for p in case["points"] if p["status"] == "ok"]


def test_quick_run_covers_the_cases_and_writes_outputs(quick):
    """Every quick case has its CSV (one row per run plus the scene's baseline run) and plot,
    and the printed table names each case with its largest stable dt."""
    cases, out, stdout = quick
    assert set(cases) == set(stc.QUICK_CASES)
    for name, case in cases.items():
        with open(out / name / f"{name}.csv", newline="") as fh:
            rows = list(csv.DictReader(fh))
        assert list(rows[0]) == list(CSV_FIELDS)
        n_ref = 1 if case["kind"] == "scene" else 0
        assert len(rows) == len(case["points"]) + n_ref
        png = out / name / f"{name}.png"
        assert png.exists() and png.stat().st_size > 5000, f"{png} missing or empty"
        line = next(l for l in stdout.splitlines() if l.startswith(name + " "))
        assert "-" != line.split()[1], f"{name}: no stability limit in the table: {line}"
    assert (out / "summary.csv").exists() and (out / "summary.txt").exists()


def test_scene_dt_used_is_the_decks(quick):
    """The recorded dt_used is the deck's whole-steps-per-cycle step, 1/(f round(1/(f dt))),
    and the deck printed the same value."""
    cases, out, _ = quick
    for p in cases["paper"]["points"]:
        n = round(1.0 / (0.5 * p["dt"]))
        assert p["dt_used"] == pytest.approx(1.0 / (0.5 * n), rel=1e-12)
        log = (Path(p["run_dir"]) / "log.lammps").read_text()
        printed = float(re.findall(r"dt used = ([0-9.eE+-]+)", log)[-1])
        assert printed == pytest.approx(p["dt_used"], rel=1e-7)


# ---------------------------------------------------------------------------------------------
# 1. unstable runs stop loudly


def assert_stopped_loudly(point):
    assert point.status == "unstable", f"not reported unstable: {point}"
    assert point.exit_code != 0
    assert point.message, "no message recorded for a stopped run"
    assert point.stop_reason in ("step", "overlap", "nan", "lost", "unstable"), point.message
    assert not point.summary_claims_success, f"{point.run_dir}/summary.json claims success"
    summary = Path(point.run_dir) / "summary.json"
    if summary.exists():
        s = Summary.load(summary)
        assert not s.finished and s.incomplete_reason(), s.data


def test_huge_damping_stops_with_a_clear_message(tmp_path):
    """gamma_n = 5000 at dt = 0.005: gamma_n dt / m_eff ~ 55 for a grain pair (limit 2). The
    engine must stop within a few steps (non-zero exit, an ERROR line naming the cause) and
    write no successful summary; the suite reports the case unstable at every tried dt."""
    case = stc.Case("gn5000", "scene", "gamma_n = 5000", dict(s=8, gamma_n=5000.0))
    settings = stc.Settings(scene_time=2.0, refine=0)
    point, frames = Scene(case, LAUNCHER, settings).run(0.005, tmp_path / "single")
    assert frames is None
    assert_stopped_loudly(point)
    assert point.message.startswith("ERROR"), point.message
    print(f"exit {point.exit_code}: {point.message}")

    r = run_case(case, LAUNCHER, tmp_path / "suite", settings, dts=(0.005, 0.01), log=print)
    assert all(p.status == "unstable" for p in r.points)
    assert math.isnan(r.dt_stable)
    row = summary_rows([r])[0]
    assert row["largest_stable_dt"].startswith("<"), row


def test_too_large_dt_is_reported_unstable(quick):
    """The paper scene at dt = 0.04 (a grain-base contact at impact speed ~5 lasts ~0.1 tau:
    2-3 steps) must be stopped; every stopped run of the quick suite has an ERROR message and
    no summary.json claiming success."""
    cases, _, stdout = quick
    p04 = next(p for p in cases["paper"]["points"] if p["dt"] == 0.04)
    assert p04["status"] == "unstable" and p04["exit_code"] != 0, p04
    assert p04["message"].startswith("ERROR"), p04
    for name, case in cases.items():
        for p in case["points"]:
            if p["status"] != "ok":
                assert p["message"], f"{name} dt {p['dt']}: stopped without a message"
                assert not p["summary_claims_success"], f"{name} dt {p['dt']}: {p}"
    assert "ENGINE DEFECT" not in stdout


def plugin_unstable_run(tmp_path):
    why = engines.get("plugin").missing()
    if why:
        pytest.skip(why)
    case = stc.Case("gn5000", "scene", "gamma_n = 5000", dict(s=8, gamma_n=5000.0))
    point, _ = Scene(case, engines.get("plugin"), stc.Settings(scene_time=2.0)).run(
        0.005, tmp_path / "plugin"
    )
    print(point)
    return point


def test_plugin_engine_stops_too(tmp_path):
    """Plugin mode runs the same styles: the same unstable run must stop (non-zero exit, no
    successful summary) and the suite must count it unstable."""
    point = plugin_unstable_run(tmp_path)
    assert point.status == "unstable" and point.exit_code != 0, point
    assert not point.summary_claims_success


def test_plugin_engine_says_why_it_stopped(tmp_path):
    point = plugin_unstable_run(tmp_path)
    assert point.message.startswith("ERROR") and point.stop_reason in ("overlap", "step"), point


def test_a_contact_blown_apart_is_never_counted_stable(tmp_path):
    """gamma_n dt / m_eff = 11 on an isolated pair: the contact must not come out as a stable
    run, whether the engine stops it (unstable) or finishes with the grains shot through each
    other (diverged: the suite compares with the ODE and refuses it)."""
    family = Creep(stc.CASE_BY_NAME["gn500_pair"], LAUNCHER, stc.QUICK)
    family.prepare(tmp_path, ())
    point = family.run_point(0.01, tmp_path / "pair")
    print(point)
    assert point.status in ("unstable", "diverged")


def test_lost_grains_leave_no_successful_summary(tmp_path):
    """overlap_limit 0 and step_limit 0 (allowed: they disable the checks) at dt = 0.04, one
    cycle: grains are shot out of the box. The run must stop, and its summary must not claim
    success."""
    case = stc.Case(
        "no_overlap_check",
        "scene",
        "overlap_limit 0, step_limit 0",
        dict(s=8, overlap_limit=0.0, step_limit=0.0),
    )
    point, _ = Scene(case, LAUNCHER, stc.Settings(scene_time=2.0)).run(0.04, tmp_path / "lost")
    assert point.exit_code != 0 and point.stop_reason == "lost", point
    assert_stopped_loudly(point)


# ---------------------------------------------------------------------------------------------
# 2. the large-gamma_n limit


def lj_curvature_at_sigma(sigma):
    """U''(sigma) of 4 eps [(s/r)^12 - (s/r)^6] with eps = 1: 4 (156 - 42) / sigma^2."""
    return 456.0 / sigma**2


@pytest.mark.parametrize("name, body", [("gn500_pair", "pair"), ("gn500_base", "base")])
def test_isolated_contact_limit_is_gamma_dt_over_m_eff_2(quick, name, body):
    """Two-body bound, from the half-step update u -> u (1 - gamma_n dt / m_eff):
    dt* = 2 m_eff / gamma_n (m_eff 0.4475 for the pair d 1.0 + 0.9, 0.81 for a grain d 0.9 on a
    fixed disk). The LJ stiffness k = U''(sigma_ij) at the start lowers it to the root of
    k dt^2/m_eff + 2 gamma_n dt/m_eff = 4 (by 0.1-0.4 % at gamma_n = 500). The bisected bracket
    [largest stable, smallest unstable] must meet [stiff root, 2 m_eff/gamma_n], allowing 2 %
    above: just beyond the limit the oscillation grows as (1 + 2 delta)^n and over the
    1100-2200 steps of a 2 tau run a few per mille can pass undetected. The bracket itself must
    be within 10 %."""
    cases, _, _ = quick
    c = cases[name]
    _, m_eff, sigma, _ = creep_bodies(body)
    bare = 2.0 * m_eff / GAMMA_N
    a, k = GAMMA_N / m_eff, lj_curvature_at_sigma(sigma) / m_eff
    stiff = (-a + math.sqrt(a * a + 4.0 * k)) / k
    lo, hi = c["dt_stable"], c["dt_unstable"]
    print(
        f"{name}: stable <= {lo}, unstable at {hi}; predicted {stiff:.6g} .. {bare:.6g} "
        f"(gamma_n dt/m_eff at the bracket: {GAMMA_N * lo / m_eff:.3f} .. "
        f"{GAMMA_N * hi / m_eff:.3f})"
    )
    assert lo is not None and hi is not None, c
    assert hi / lo <= 1.10, f"bracket too wide: {lo} .. {hi}"
    assert lo <= 1.02 * bare, f"stable at {lo}, beyond the two-body bound {bare}"
    assert hi >= 0.99 * stiff, f"unstable at {hi}, below the two-body bound {stiff}"
    # below the limit the creep matches its ODE (O(dt) error, half-step damping bias)
    small = [p for p in stable_points(c) if p["dt_used"] <= 0.5 * lo]
    assert small and max(p["error"] for p in small) < 1e-3


def test_scene_limit_is_the_chain_bound(quick):
    """In the layer a grain touches several others. The scene starts as a square grid of
    touching grains: each row is a ring whose alternating mode damps at lambda_D = 4 gamma_n/m
    = 2 gamma_n/m_eff, so the two-body bound halves: gamma_n dt*/m_eff ~ 1 (m_eff = 0.45)
    instead of 2. Allowed 0.75-1.35: the masses 0.81-1 move the mode (localised on the lighter
    grains) by ~10 %, and the lightest grains' contacts sit close to the cutoff (r = 1 against
    r_c = 1.12 sigma_ij >= 1.01), where an unstable oscillation opens the contact and chatters
    instead of blowing up, so a run may survive somewhat beyond the linear bound. Also: the
    run cannot be stopped below the smallest linear bound of the contact network over the run
    (10 % margin: the runs at different dt visit different configurations), and must be
    stopped below the isolated-pair bound of even the heaviest pair, 2 x 0.5 / gamma_n."""
    cases, _, _ = quick
    c = cases["gn500"]
    lo, hi = c["dt_stable"], c["dt_unstable"]
    pred = c["predictions"]
    mid = math.sqrt(lo * hi)
    print(
        f"gn500 scene: stable <= {lo}, unstable at {hi}: gamma_n dt/m_eff = "
        f"{GAMMA_N * lo / 0.45:.3f} .. {GAMMA_N * hi / 0.45:.3f}; network bound at t = 0 "
        f"{pred['network_initial']:.4g}, over the run {pred['network']:.4g} .. "
        f"{pred['network_max']:.4g}"
    )
    assert lo is not None and hi is not None
    assert 0.75 <= GAMMA_N * mid / 0.45 <= 1.35
    assert hi >= 0.9 * pred["network"]
    assert hi <= 2.0 * 0.5 / GAMMA_N


# ---------------------------------------------------------------------------------------------
# 3. damping off: energy error ~ dt^2


def test_energy_error_scales_as_dt_squared(quick):
    """gamma_n = gamma_s = mu = 0: rms |E(t) - E(0)| / <KE> over the run, at the stable dts at
    most half the largest stable one (where every contact spans many steps). Expected slope 2;
    allowed 1.7-2.3 and 2.8-5.7 per halving of dt, because a few hard base impacts dominate
    each run and the chaotic runs differ in which ones (about +-15 % per point)."""
    cases, _, _ = quick
    c = cases["damping_off"]
    limit = c["dt_stable"]
    pts = sorted(
        (p for p in stable_points(c) if p["dt_used"] <= 0.5 * limit), key=lambda p: p["dt_used"]
    )
    dts = np.array([p["dt_used"] for p in pts])
    err = np.array([p["error"] for p in pts])
    print(
        "damping off: "
        + ", ".join(f"dt {d:g}: {e:.3e}" for d, e in zip(dts, err))
        + f"; largest stable dt {limit}"
    )
    assert len(pts) >= 3, "too few stable points below half the stability limit"
    slope = np.polyfit(np.log(dts), np.log(err), 1)[0]
    print(f"log-log slope {slope:.3f}")
    assert 1.7 <= slope <= 2.3
    for (d1, e1), (d2, e2) in zip(zip(dts, err), zip(dts[1:], err[1:])):
        if abs(d2 / d1 - 2.0) < 1e-6:
            assert 2.8 <= e2 / e1 <= 5.7, f"dt {d1} -> {d2}: error ratio {e2 / e1:.2f}"
    assert max(abs(p["error2"]) for p in pts) <= max(err), "drift larger than the rms error"


# ---------------------------------------------------------------------------------------------
# fast impact: restitution against the ODE


def test_impact_restitution_converges_to_the_ode(quick):
    """v = 10 onto a base disk: at dt = 0.00125 the phase-mean restitution is within 1 % of the
    ODE (README: a grain on a base disk is within 0.7 % at dt = 0.005 for v <= 8), and dt = 0.04
    (0.4 per step at 10 sigma/tau, while only 0.28 separate the cutoff 1.12 sigma_ij from the
    overlap limit 0.7 sigma_ij, sigma_ij = 0.665) is not counted stable."""
    cases, _, _ = quick
    c = cases["impact_v10"]
    by_dt = {p["dt"]: p for p in c["points"] if p["role"] == "ladder"}
    assert by_dt[0.00125]["status"] == "ok" and by_dt[0.00125]["error"] < 0.01
    assert by_dt[0.04]["status"] != "ok"
    assert c["dt_stable"] < 0.04


# ---------------------------------------------------------------------------------------------
# 4. the command line


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--cases", "nosuch"], "invalid choice: 'nosuch'"),
        (["--engine", "lammps9"], "unknown engine 'lammps9': one of launcher, plugin"),
        (["--dts", "0.005", "-0.01"], "a time step must be a finite number > 0"),
        (["--dts", "fast"], "'fast' is not a number"),
        (["--refine", "-1"], "must be >= 0"),
        (["--jobs", "0"], "must be >= 1"),
        (["--bogus"], "unrecognized arguments: --bogus"),
    ],
)
def test_bad_cli_input_exits_2(args, needle):
    res = cli(*args, timeout=60)
    print(res.stderr)
    assert res.returncode == 2, (res.returncode, res.stderr)
    assert needle in res.stderr
    assert "usage:" in res.stderr


def test_unavailable_reference_engine_is_reported():
    if not engines.get("reference").missing():
        pytest.skip("the reference kernel is built: nothing to report")
    res = cli("--engine", "reference", "--cases", "gn500_pair", timeout=60)
    assert res.returncode == 1 and "unavailable" in res.stderr, res.stderr


# ---------------------------------------------------------------------------------------------
# the reference kernel (skipped when it is not in the build)


@pytest.fixture
def reference():
    kernel = engines.get("reference")
    why = kernel.missing()
    if why:
        pytest.skip(why)
    return kernel


def test_reference_stops_an_unstable_scene(reference, tmp_path):
    case = stc.Case("gn5000", "scene", "gamma_n = 5000", dict(s=8, gamma_n=5000.0))
    point, _ = Scene(case, reference, stc.Settings(scene_time=2.0)).run(0.005, tmp_path / "ref")
    print(point)
    assert_stopped_loudly(point)


def test_reference_two_body_limit(reference, tmp_path):
    r = run_case(
        stc.CASE_BY_NAME["gn500_pair"],
        reference,
        tmp_path,
        stc.QUICK,
        dts=(0.00125, 0.0025),
        log=print,
    )
    predicted = 2.0 * M_EFF_PAIR / GAMMA_N
    print(f"reference: stable <= {r.dt_stable}, unstable {r.dt_unstable}, predicted {predicted}")
    assert r.dt_stable <= 1.02 * predicted <= 1.03 * r.dt_unstable


# ---------------------------------------------------------------------------------------------
# long: the full settings on the gamma_n = 50 contacts (stiffness matters there)


@pytest.mark.long
@pytest.mark.parametrize("body", ["pair", "base"])
def test_gamma_50_limit_includes_the_stiffness(tmp_path, body):
    """At gamma_n = 50 the limit is near dt = 0.017-0.03, where the LJ stiffness matters:
    b + 2 a < 4 with a = gamma_n dt / m_eff, b = U''(r) dt^2 / m_eff lowers the limit by 8 %
    (pair) and 23 % (base) at the start, r = sigma_ij (U'' = 456 eps / sigma^2), less as the
    contact creeps open. The bracket must lie between the two values."""
    r = run_case(stc.CASE_BY_NAME[f"gn50_{body}"], LAUNCHER, tmp_path, stc.FULL, log=print)
    _, m_eff, sigma, _ = creep_bodies(body)
    a, k = 50.0 / m_eff, lj_curvature_at_sigma(sigma) / m_eff
    stiff = (-a + math.sqrt(a * a + 4.0 * k)) / k
    bare = 2.0 * m_eff / 50.0
    print(
        f"gn50_{body}: stable <= {r.dt_stable}, unstable {r.dt_unstable}; "
        f"predicted {stiff:.5g} (stiffness at contact) .. {bare:.5g} (none)"
    )
    assert r.dt_unstable / r.dt_stable <= 1.10
    assert r.dt_stable <= 1.02 * bare and r.dt_unstable >= 0.99 * stiff

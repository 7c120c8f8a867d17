# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The figure commands on tiny sweeps: every figure is drawn on every engine, the numbers it
plots (the CSV written beside each picture, units in its header) are those of the sweep tables
and point summaries, and the picture is what --redraw draws from that CSV alone; a relative --out
is the caller's directory; the --full estimates come from steady-state rates, and the help text
quotes no timing (docs/timings.md holds them)."""

import csv
import os
import re
import shutil
from pathlib import Path

import pytest

from analysis import engines, figures, parameters, reproduce
from analysis.results import Summary
from analysis.reproduce import FIGURES, PAPER
from tests.support import commands

REPO = Path(__file__).resolve().parents[2]


def rows(path):
    """The rows of a CSV, keyed by column name (a figure's header without its unit)."""
    with open(path, newline="") as fh:
        return [{k.split(" (")[0]: v for k, v in r.items()} for r in csv.DictReader(fh)]


ENGINES = ("launcher", "plugin", "reference")


def reproduce_tiny(engine, out):
    """Every figure at the smallest fidelity on one engine; the tiny output directory."""
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())
    proc = commands.analysis("reproduce", "--tiny", "--engine", engine, "--out", out)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    (out / "tiny" / "stdout.txt").write_text(proc.stdout)
    return out / "tiny"


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    """engine -> its tiny output directory, each engine run once per module."""
    done = {}

    def get(engine):
        if engine not in done:
            done[engine] = reproduce_tiny(engine, tmp_path_factory.mktemp(f"reproduce-{engine}"))
        return done[engine]

    return get


@pytest.fixture(scope="module", params=ENGINES)
def every_figure(request, reproduced):
    return request.param, reproduced(request.param)


@pytest.fixture(scope="module")
def tiny(reproduced):
    return reproduced("launcher")


@pytest.mark.parametrize("name", sorted(PAPER))
def test_every_figure_on_every_engine(every_figure, name):
    engine, tiny_dir = every_figure
    png = tiny_dir / "figures" / f"{name}.png"
    assert png.stat().st_size > 10000, f"{name} on {engine}"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    plotted = rows(tiny_dir / "figures" / f"{name}.csv")
    assert plotted, f"{name} on {engine} plotted no numbers"
    for r in rows(tiny_dir / "sweeps" / name / "results.csv"):
        summary = Summary.load(tiny_dir / "sweeps" / name / "points" / r["dir"]).data
        assert summary["engine"] == ("reference" if engine == "reference" else "lammps")
        assert summary["status"] == "finished" and summary["finished"] is True


@pytest.mark.parametrize("name", ["fig2", "fig5", "controls", "gamma"])
def test_figure_is_drawn(tiny, name):
    png = tiny / "figures" / f"{name}.png"
    assert png.stat().st_size > 10000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_contour_data_match_the_sweep_table(tiny):
    table = {(r["f"], r["s"]): r for r in rows(tiny / "sweeps" / "fig2" / "results.csv")}
    plotted = rows(tiny / "figures" / "fig2.csv")
    assert len(plotted) == len(table) == 4
    for p in plotted:
        r = table[(p["f"], p["s"])]
        assert float(p["flow"]) == pytest.approx(float(r["flow"]), rel=1e-12)
        summary = Summary.load(tiny / "sweeps" / "fig2" / "points" / r["dir"]).data
        assert float(p["flow"]) == pytest.approx(summary["overall"]["v"], rel=1e-9)


def test_profile_data_match_the_point_summaries(tiny):
    """The profile figure plots the points' measured levels (profiles.csv: the honest values and
    errors of each level), and those agree with the engine's own block values in the summaries
    (two estimators of the same mean: within their errors)."""
    table = {r["s"]: r for r in rows(tiny / "sweeps" / "fig5" / "results.csv")}
    measured = {
        (r["s"], round(float(r["z"]), 6)): r
        for r in rows(tiny / "sweeps" / "fig5" / "profiles.csv")
    }
    plotted = rows(tiny / "figures" / "fig5.csv")
    assert {p["s"] for p in plotted} == set(table)
    for s, r in table.items():
        summary = Summary.load(tiny / "sweeps" / "fig5" / "points" / r["dir"]).data
        levels = {round(l["z"], 6): l for l in summary["levels"]}
        mine = [p for p in plotted if p["s"] == s]
        assert mine
        for p in mine:
            z = round(float(p["z"]), 6)
            level, point = levels[z], measured[s, z]
            assert float(p["v"]) == pytest.approx(float(point["v"]), rel=1e-9)
            assert float(p["err"]) == pytest.approx(float(point["err"]), rel=1e-9, abs=1e-15)
            if level["err"] is not None:
                spread = 4 * (float(point["err"]) + level["err"])
                assert abs(float(p["v"]) - level["v"]) <= spread, (s, z, p["v"], level["v"])
            assert level["count"] >= 2.0  # sparse levels are left out of profiles


def test_gamma_and_control_data_match_the_tables(tiny):
    for name, key in (("gamma", ("s", "f")), ("controls", ("base", "mirror"))):
        table = {tuple(r[k] for k in key): r for r in rows(tiny / "sweeps" / name / "results.csv")}
        plotted = rows(tiny / "figures" / f"{name}.csv")
        assert len(plotted) == len(table)
        for p in plotted:
            r = table[tuple(p[k] for k in key)]
            assert float(p["flow"]) == pytest.approx(float(r["flow"]), rel=1e-12)
            assert float(p["err"]) == pytest.approx(float(r["err"]), rel=1e-12)


def test_unknown_figure_is_refused(tmp_path):
    proc = commands.analysis("figure", "fig9", "--out", tmp_path / "x")
    assert proc.returncode == 2 and "invalid choice" in proc.stderr
    assert not (tmp_path / "x").exists()


def test_the_picture_is_what_its_csv_redraws(tiny, tmp_path):
    copy = tmp_path / "figures"
    shutil.copytree(tiny / "figures", copy)
    for png in copy.glob("*.png"):
        png.unlink()
    proc = commands.analysis("reproduce", "--redraw", copy, timeout=300)
    assert proc.returncode == 0, proc.stderr
    for name in PAPER:
        assert (copy / f"{name}.png").read_bytes() == (
            tiny / "figures" / f"{name}.png"
        ).read_bytes()
    (copy / "fig2.csv").unlink()
    proc = commands.analysis("figure", "fig2", "--redraw", copy, timeout=300)
    assert proc.returncode == 1 and "fig2.csv is missing" in proc.stderr


def test_figure_tables_give_units_and_how_each_point_ran(tiny):
    header = (tiny / "figures" / "fig2.csv").read_text().splitlines()[0]
    assert header == (
        "f (1/tau),s (teeth),flow (sigma/tau),err (sigma/tau),blocks,dt_used (tau),status,"
        "retry,flag,error_from,replicas,cycles_used"
    )
    for name in ("fig2", "gamma", "controls", "fig5"):
        for r in rows(tiny / "figures" / f"{name}.csv"):
            f = float(r.get("f") or FIGURES[name].fixed["f"])
            assert float(r["dt_used"]) == parameters.dt_used(f, 0.005)
            assert r["retry"] == "" and r["status"] == "ok"


def test_full_estimates_come_from_steady_state_rates(tiny):
    """The tiny runs are far too short to time a rate: the estimates are the cost model's at the
    engine's steady-state rate, never the tiny runs' start-up-bound cost per grain-step."""
    stdout = (tiny / "stdout.txt").read_text()
    assert "steady-state rate in analysis/cost.py: no point here ran long enough" in stdout
    launcher = engines.get("launcher")
    for name in PAPER:
        fig = FIGURES[name]
        (line,) = [l for l in stdout.splitlines() if l.startswith(f"{name} ")]
        printed = float(line.split()[-1])
        assert printed == pytest.approx(
            reproduce.full_cost_estimate(fig, launcher) / 3600, abs=0.051
        )


def test_a_relative_out_from_outside_the_repository(tmp_path):
    """Run from another directory, a relative --out (the default too) is that directory's: the
    sweep and the figure both, and nothing lands in the repository."""
    if engines.get("reference").missing():
        pytest.skip(engines.get("reference").missing())
    before = sorted((REPO / "runs").rglob("controls.csv")) if (REPO / "runs").exists() else []
    env = {**os.environ, "PYTHONPATH": str(REPO), "SAWTOOTH_BUILD": str(engines.build_dir())}
    for out in (["--out", "rel"], []):
        proc = commands.analysis(
            "figure",
            "controls",
            "--tiny",
            "--engine",
            "reference",
            *out,
            cwd=tmp_path,
            env=env,
            timeout=600,
        )
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        where = tmp_path / (out[1] if out else "runs/reproduce") / "tiny"
        assert (where / "figures" / "controls.png").exists()
        assert (where / "sweeps" / "controls" / "results.csv").exists()
    after = sorted((REPO / "runs").rglob("controls.csv")) if (REPO / "runs").exists() else []
    assert after == before


def test_help_points_at_the_timing_table():
    proc = commands.analysis("reproduce", "--help")
    assert "docs/timings.md" in proc.stdout
    duration = r"\b(\d+(\.\d+)?\s*(s|sec|seconds?|min|minutes?|h|hours?)\b|half an hour|an hour)"
    assert not re.search(duration, proc.stdout.replace("--full", "")), proc.stdout


def test_figures_header_helpers():
    assert figures.header("flow") == "flow (sigma/tau)" and figures.header("status") == "status"


# ---------------------------------------------------------------------------------------------
# the quasi-2D cell's figures: several sweeps (parts) drawn together, run by `figure` only

CELL_FIGURES = sorted(set(FIGURES) - set(PAPER))


@pytest.fixture(scope="module", params=ENGINES)
def cell_tiny(request, tmp_path_factory):
    """engine, the tiny output directory of the cell's figures run on it."""
    engine = request.param
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())
    out = tmp_path_factory.mktemp(f"cell-{engine}")
    proc = commands.analysis("figure", *CELL_FIGURES, "--tiny", "--engine", engine, "--out", out)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return engine, out / "tiny"


def test_reproduce_runs_the_papers_figures_and_not_the_cells():
    assert CELL_FIGURES == ["cell_gap", "cell_profiles", "cell_row"]
    assert all(FIGURES[n].parts and not FIGURES[n].paper for n in CELL_FIGURES)
    assert all(not FIGURES[n].parts for n in PAPER)


def test_every_part_of_a_cell_figure_is_its_own_sweep_and_plotted(cell_tiny):
    """Each part's sweep (sweeps/NAME/PART) ran its points on the engine, in the part's
    dimension; the figure's CSV holds every part's points under its label, the flows those of the
    part's results table (the profiles: the levels of the part's points)."""
    engine, tiny = cell_tiny
    for name in CELL_FIGURES:
        fig = FIGURES[name]
        plotted = rows(tiny / "figures" / f"{name}.csv")
        assert (tiny / "figures" / f"{name}.png").stat().st_size > 10000
        assert {p["part"] for p in plotted} == {part.label for part in fig.parts}
        for part in fig.parts:
            sweep = tiny / "sweeps" / name / part.directory
            table = rows(sweep / "results.csv")
            assert table and all(r["status"] == "ok" for r in table)
            mine = [p for p in plotted if p["part"] == part.label]
            for r in table:
                summary = Summary.load(sweep / "points" / r["dir"]).data
                assert summary["engine"] == ("reference" if engine == "reference" else "lammps")
                dimension = {**fig.fixed, **part.fixed}.get("dimension", 2)
                assert int(summary["parameters"]["dimension"]) == dimension
                match = [p for p in mine if all(p[k] == r[k] for k in part.grids["tiny"])]
                assert match, (name, part.label, r["dir"])
                if not fig.profile:
                    assert float(match[0]["flow"]) == pytest.approx(float(r["flow"]), rel=1e-12)

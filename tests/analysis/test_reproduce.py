# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The figure commands on tiny sweeps: every figure is drawn on every engine, and the numbers it
plots (the CSV written beside each picture) are those of the sweep tables and point summaries."""

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from analysis import engines
from analysis.results import Summary
from analysis.reproduce import FIGURES

REPO = Path(__file__).resolve().parents[2]


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


ENGINES = ("launcher", "plugin", "reference")


def reproduce_tiny(engine, out):
    """Every figure at the smallest fidelity on one engine; the tiny output directory."""
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "analysis",
            "reproduce",
            "--tiny",
            "--engine",
            engine,
            "--out",
            str(out),
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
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


@pytest.mark.parametrize("name", sorted(FIGURES))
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
    table = {r["s"]: r for r in rows(tiny / "sweeps" / "fig5" / "results.csv")}
    plotted = rows(tiny / "figures" / "fig5.csv")
    assert {p["s"] for p in plotted} == set(table)
    for s, r in table.items():
        summary = Summary.load(tiny / "sweeps" / "fig5" / "points" / r["dir"]).data
        levels = {round(l["z"], 6): l for l in summary["levels"]}
        mine = [p for p in plotted if p["s"] == s]
        assert mine
        for p in mine:
            level = levels[round(float(p["z"]), 6)]
            assert float(p["v"]) == pytest.approx(level["v"], rel=1e-9)
            assert float(p["err"]) == pytest.approx(level["err"], rel=1e-9, abs=1e-15)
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
    proc = subprocess.run(
        [sys.executable, "-m", "analysis", "figure", "fig9", "--out", str(tmp_path / "x")],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2 and "invalid choice" in proc.stderr
    assert not (tmp_path / "x").exists()

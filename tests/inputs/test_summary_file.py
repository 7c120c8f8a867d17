# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""summary.json as both engines write it for the scene: numbers that read back exactly, valid
JSON for any output path, and the same keys at every level, so that one reader serves both."""

import json

import pytest

from analysis import engines
from tests.support import scene
from tests.support.scene import ENGINES, TINY


@pytest.mark.parametrize("engine", ENGINES)
def test_summary_numbers_read_back_exactly(engine, tmp_path):
    # f = 0.3: N = 667 steps per cycle, dt = 1/(f N) is no short decimal
    scene.run_on(engine, tmp_path, **dict(TINY, f=0.3, cycles=2, equilibrate=0, blocks=1)).check()
    s = scene.summary(tmp_path / "summary.json")
    assert s["steps_per_cycle"] == 667 and s["dt_used"] == 1.0 / (0.3 * 667)


def test_kernel_summary_is_valid_for_any_path(tmp_path):
    # a TAB, non-ASCII characters and a byte that is not UTF-8 (0xff) in the directory name
    out = tmp_path / "caf\u00e9 \t\U0001F600\udcff"
    options = [f"--{k}={v}" for k, v in dict(TINY, cycles=2, equilibrate=0, blocks=1).items()]
    # the kernel prints the path too: its output is read leniently
    proc = engines.get("reference").run([*options, f"--out={out}"], tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr[-1000:]
    text = (out / "summary.json").read_bytes().decode("ascii")
    shown = str(out.resolve()).encode("utf-8", "surrogateescape").decode("utf-8", "replace")
    assert json.loads(text)["parameters"]["out"] == shown


# Keys only the kernel writes: its variant is chosen by the integrator (on the LAMMPS side the
# pair style logs its own), and the box and valley line are made by the kernel's scene builder
# (the deck makes them in LAMMPS, where the fix only measures).
KERNEL_ONLY = {"variant", "box", "valley_y"}


def test_both_engines_write_the_same_summary_keys(tmp_path):
    """One reader for both engines: the same keys at every level of summary.json (apart from
    KERNEL_ONLY), the same scene (grains and base disks, built independently), and a cost that
    is what its parts say."""
    s = {}
    for engine in ("launcher", "reference"):
        scene.run_on(engine, tmp_path / engine, **TINY, skin=0.5).check()
        s[engine] = scene.summary(tmp_path / engine / "summary.json")
    lmp, ref = s["launcher"], s["reference"]
    assert set(lmp) == set(ref) - KERNEL_ONLY
    for key in ("provenance", "overall"):
        assert set(lmp[key]) == set(ref[key]), key
    assert set(lmp["levels"][0]) == set(ref["levels"][0])
    assert lmp["parameters"]["skin"] == ref["parameters"]["skin"] == 0.5
    assert (lmp["grains"], lmp["base_disks"]) == (ref["grains"], ref["base_disks"])
    assert lmp["base_disks"] > 0
    for summary in (lmp, ref):
        steps = summary["steps_per_cycle"] * TINY["cycles"]
        assert (summary["first_step"], summary["step"], summary["steps_done"]) == (0, steps, steps)
        assert summary["wall_time"] > 0
        assert summary["grain_steps_per_second"] == pytest.approx(
            summary["steps_done"] * summary["grains"] / summary["wall_time"], rel=1e-12
        )


# the cells of the 3D test: walls (their friction set apart from the grains'), a period, the
# slab; the depths are the grid's max(1, floor(gap)) of docs/model.md, the slab's one
CELLS = [
    (dict(cell="walls", gap=2, mu_w=0.3, gamma_s_w=2), dict(gap=2, depths=2, walls=True)),
    (dict(cell="periodic", gap=3), dict(gap=3, depths=3, walls=False)),
    (dict(cell="slab"), dict(gap=None, depths=1, walls=False)),
]


@pytest.mark.parametrize("cell, expected", CELLS, ids=[c["cell"] for c, _ in CELLS])
def test_both_engines_describe_the_cell_alike(tmp_path, cell, expected):
    """In 3D both summaries carry "dimension": "3", the box with the cell's depth and the cell
    object, with the same keys and the values the run was given (the box's x and its top too:
    both engines build the scene independently)."""
    s = {}
    for engine in ("launcher", "reference"):
        variables = dict(TINY, cycles=2, equilibrate=0, blocks=1, dimension=3, **cell)
        scene.run_on(engine, tmp_path / engine, **variables).check()
        s[engine] = scene.summary(tmp_path / engine / "summary.json")
    lmp, ref = s["launcher"], s["reference"]
    assert set(lmp) == set(ref) - (KERNEL_ONLY - {"box"})
    assert lmp["dimension"] == ref["dimension"] == "3"
    assert lmp["cell"] == ref["cell"]
    gap = expected["gap"]
    walls = expected["walls"]
    assert lmp["cell"] == {
        "kind": cell["cell"],
        "gap": gap,
        "depths": expected["depths"],
        "walls": walls,
        "periodic_z": cell["cell"] == "periodic",
        "mu_w": cell.get("mu_w") if walls else None,
        "gamma_s_w": cell.get("gamma_s_w") if walls else None,
    }
    assert set(lmp["box"]) == set(ref["box"]) == {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"}
    # the bottom of the box is each engine's own (docs/kernel.md: 5 below the valley line in the
    # kernel, base_d + 0.5 in the deck; no grain goes below the base)
    for key in ("xlo", "xhi", "yhi"):
        assert lmp["box"][key] == pytest.approx(ref["box"][key], rel=1e-12, abs=1e-12), key
    assert lmp["box"]["ylo"] < lmp["box"]["yhi"] and ref["box"]["ylo"] < ref["box"]["yhi"]
    half = gap / 2 if gap is not None else None
    assert lmp["box"]["zlo"] == ref["box"]["zlo"] == (-half if half is not None else None)
    assert lmp["box"]["zhi"] == ref["box"]["zhi"] == half
    assert lmp["grains"] == ref["grains"] == TINY["width"] * TINY["h"] * expected["depths"]


# the deck's cell with walls at gap 2 (two depths, z = -0.5 and 0.5), the back one deleted
# before the measurement starts: one depth built where the grid's rule says two; then the run
# continued from a restart file written after the grains have moved off their depth
ONE_DEPTH = (
    engines.DECK_HEAD + "include ${inputs}/scene.lmp\n"
    "region back block INF INF INF INF 0.25 INF units box\ndelete_atoms region back\n"
    "include ${inputs}/dynamics.lmp\ninclude ${inputs}/measure.lmp\n"
    "run $(v_steps_per_cycle)\nwrite_restart ${out}/state.restart\n"
)
CONTINUED = (
    engines.DECK_HEAD + "read_restart ${restart_file}\n"
    "include ${inputs}/dynamics.lmp\ninclude ${inputs}/measure.lmp\nrun ${nsteps} upto\n"
)


def test_the_3d_summary_counts_the_depths_built(tmp_path):
    """fix flow/strata reports the depths its grains were built at, not what the grid's rule
    would give for the gap, and a continued run the depths its restart file records (its grains
    by then at as many depths as there are grains)."""
    cell = dict(TINY, cycles=2, equilibrate=0, blocks=2, dimension=3, cell="walls", gap=2)
    first = tmp_path / "first"
    engines.run_lammps(ONE_DEPTH, first, variables=dict(cell, out=first)).check()
    s = scene.summary(first / "summary.json")
    assert s["grains"] == TINY["width"] * TINY["h"]
    assert s["cell"]["depths"] == 1 and s["cell"]["gap"] == 2
    then = tmp_path / "continued"
    variables = dict(cell, out=then, resume="yes", restart_file=first / "state.restart")
    engines.run_lammps(CONTINUED, then, variables=variables).check()
    s = scene.summary(then / "summary.json")
    assert s["finished"] and s["first_step"] > 0
    assert s["cell"]["depths"] == 1


def test_a_2d_summary_says_nothing_of_a_cell(tmp_path):
    """The 3D keys are the cell's: a 2D run's summary has neither of them on either engine, nor
    LAMMPS's a box."""
    for engine in ("launcher", "reference"):
        scene.run_on(
            engine, tmp_path / engine, **dict(TINY, cycles=2, equilibrate=0, blocks=1)
        ).check()
        s = scene.summary(tmp_path / engine / "summary.json")
        assert "dimension" not in s and "cell" not in s, engine
        assert ("box" in s) == (engine == "reference"), engine

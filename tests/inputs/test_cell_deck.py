# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The scene deck's cell (dimension 3, docs/cell.md): the slab is the 2D scene to round-off; the
cell's bad input stops with an ERROR naming the value before anything is built; the cell with
walls runs on 2 ranks as on 1 and through the harness, ending with a summary; its initial grid
and velocities are those of docs/model.md."""

import numpy as np
import pytest

from analysis import api, lammps_files, parameters
from tests.support import scene

# a small scene: 1000 steps of it take a second or two
SMALL = dict(s=4, h=4, width=20, cycles=3, equilibrate=0, blocks=1, restarts="none")
STATE = (
    "dump cell_state grains custom 100 ${out}/state.dump id x y z vx vy vz omegax omegay omegaz "
    "radius mass\n"
    "dump_modify cell_state sort id format float %.17g\n"
)
# the largest difference between the slab and the 2D scene, in positions (sigma), velocities
# (sigma/tau) and spins (1/tau): the two compute the same law in different orders of operations,
# and the layer's collisions amplify the round-off about tenfold every 200 steps (measured over
# four seeds at h = 4 and 8: at most 1.2e-12 up to step 400 and 3.2e-9 at step 1000). A wrong
# force shows at once; the bounds leave the round-off room to grow and nothing else.
SLAB_BOUND_EARLY = 1e-11  # steps 100-400
SLAB_BOUND = 1e-7  # step 1000


def frames(path):
    steps, columns = lammps_files.read_dump_frames(path)
    return dict(zip(steps, [{k: v[i] for k, v in columns.items()} for i in range(len(steps))]))


def run_with_state(tmp_path, name, **variables):
    out = tmp_path / name
    scene.run_scene(out, deck=_deck(tmp_path), **{**SMALL, "dump_every": 0, **variables}).check()
    return frames(out / "state.dump"), out


def _deck(tmp_path):
    path = tmp_path / "in.state"
    path.write_text(scene.deck_text(before_run=STATE))
    return path


def test_slab_is_the_2d_scene(tmp_path):
    plane, _ = run_with_state(tmp_path, "2d")
    slab, slab_out = run_with_state(tmp_path, "slab", dimension=3, cell="slab")
    # the same initial state, bit for bit
    for k in ("x", "y", "vx", "vy", "omegaz", "radius", "mass"):
        assert np.array_equal(plane[0][k], slab[0][k]), k
    for k in ("z", "vz", "omegax", "omegay"):
        assert not slab[1000][k].any(), k  # nothing leaves the plane

    def worst(step):
        return max(
            np.abs(plane[step][k] - slab[step][k]).max() for k in ("x", "y", "vx", "vy", "omegaz")
        )

    assert max(worst(step) for step in (100, 200, 300, 400)) <= SLAB_BOUND_EARLY
    assert worst(1000) <= SLAB_BOUND, worst(1000)
    moved = np.abs(plane[1000]["x"] - plane[0]["x"]).max()
    assert moved > 0.1  # the grains have moved and collided
    summ = scene.summary(slab_out)
    assert summ["parameters"]["dimension"] == 3 and summ["parameters"]["cell"] == "slab"


@pytest.mark.parametrize(
    "variables, message",
    [
        (dict(gap=0.95), "gap = 0.95 is not allowed (the walls must leave room for the largest"),
        (
            dict(cell="periodic", gap=2),
            "gap = 2 is not allowed (a grain must meet at most one periodic image of another",
        ),
        (dict(field="yes"), "field = yes is not allowed (the flow field (field yes) is for"),
        (dict(image="yes"), "image = yes is not allowed (the Fig. 1 snapshot (image yes) is"),
        (dict(dimension=4), "dimension = 4 is not allowed; it must be one of 2,3"),
        (dict(cell="box"), "cell = box is not allowed; it must be one of walls,periodic,slab"),
        (dict(mu_w=-1), "mu_w = -1 is not allowed; it must be a finite number in [0, inf)"),
        (dict(gamma_s_w="mu"), "gamma_s_w = mu is not allowed; it must be a finite number in"),
    ],
    ids=["gap_walls", "gap_periodic", "field", "image", "dimension", "cell", "mu_w", "word"],
)
def test_bad_cell_input_stops_before_anything_is_built(tmp_path, variables, message):
    res = scene.run_scene(tmp_path, **{**SMALL, "dimension": 3, **variables})
    assert res.returncode != 0
    assert "ERROR" in res.output and message in res.output, res.output[-1500:]
    assert "Created orthogonal box" not in res.output
    assert {p.name for p in tmp_path.iterdir()} <= {"log.lammps"}


def test_bad_values_pass_in_2d(tmp_path):
    """The cell's rules are the cell's: a 2D run with gap 0.5 runs (the gap is not used)."""
    scene.run_scene(tmp_path, **{**SMALL, "cycles": 1, "gap": 0.5}).check()


def test_cell_grid_and_velocities(tmp_path):
    """walls, gap 2.5: n_z = 2 depths at -gap/2 + (k + 1/2) gap/2, every grain at unit speed,
    in directions that leave the plane, masses sigma^3, the walls at +-gap/2."""
    out = tmp_path / "walls"
    deck = tmp_path / "in.initial"
    deck.write_text(
        scene.deck_text(
            before_run="write_dump grains custom ${out}/initial.dump id x y z vx vy vz radius "
            "mass modify sort id format float %.17g\n",
            stop=True,
        )
    )
    scene.run_scene(out, deck=deck, **{**SMALL, "dimension": 3, "gap": 2.5}).check()
    a = lammps_files.read_dump(out / "initial.dump")
    assert sorted(set(np.round(a["z"], 12))) == [-0.625, 0.625]
    assert len(a["z"]) == 2 * 4 * 20
    speed = np.sqrt(a["vx"] ** 2 + a["vy"] ** 2 + a["vz"] ** 2)
    np.testing.assert_allclose(speed, 1.0, rtol=1e-12)
    assert np.abs(a["vz"]).mean() > 0.3  # isotropic in space: <|v_z|> = 1/2
    np.testing.assert_allclose(a["mass"], (2 * a["radius"]) ** 3, rtol=1e-12)


def thermo_lines(log):
    table = lammps_files.read_thermo(log)
    return np.column_stack([table[k] for k in ("Step", "v_T_grains", "v_flow")])


CELL = dict(SMALL, dimension=3, gap=2, h=2, cycles=1, thermo_cycles=0)


def test_cell_on_two_ranks_as_on_one(tmp_path):
    """The first steps' thermo of the cell with walls (gap 2, h 2) is the same on 2 ranks as on
    1 to round-off: the forces are summed in other orders, nothing else differs. A wall that
    acted on rank 0's grains only lets the others through (LAMMPS's "Lost atoms"); walls without
    their tangential damping on rank 1 leave the temperature of step 20 off by 30 %."""
    one = tmp_path / "one"
    two = tmp_path / "two"
    v = dict(CELL, thermo_cycles=0, cycles=1)
    deck = tmp_path / "in.thermo"
    deck.write_text(scene.deck_text(before_run="thermo 20\n"))
    scene.run_scene(one, deck=deck, **v).check()
    scene.run_scene(two, deck=deck, np=2, **v).check()
    a, b = thermo_lines(one / "log.lammps"), thermo_lines(two / "log.lammps")
    first = a[:, 0] <= 200
    assert first.sum() >= 10
    np.testing.assert_allclose(b[first], a[first], rtol=1e-9, atol=1e-12)
    assert a[first][-1, 1] != a[first][0, 1]  # the temperature moved


def test_cell_runs_through_the_harness(tmp_path):
    """... and its walls take the grains' mu and gamma_s unless told otherwise."""
    summ = api.run(tmp_path / "point", engine="launcher", **CELL, mu=0.4, gamma_s_w=2)
    assert summ.status == "finished" and summ.ended_by == "cycles"
    p = summ.data["parameters"]
    assert p["dimension"] == 3 and p["cell"] == "walls" and p["mu_w"] == 0.4 and p["gamma_s_w"] == 2
    assert np.isfinite(summ.data["overall"]["v"])


def test_the_harness_knows_the_cell_variables():
    specs = parameters.SPECS
    assert specs["dimension"].default == "2" and specs["dimension"].choices == ("2", "3")
    assert specs["cell"].choices == ("walls", "periodic", "slab")
    assert specs["gap"].default == 1.05 and specs["gap"].low == 0 and specs["gap"].low_open
    assert specs["mu_w"].default == "mu" and specs["gamma_s_w"].default == "gamma_s"
    assert specs["mu_w"].type == "real" and specs["gamma_s_w"].low == 0

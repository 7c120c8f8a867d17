# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""fix base/contact: the grains' contacts with the rigid base of fix vibrate, found from the base's
rest positions instead of LAMMPS's lists. The pair style computing the same contacts from its lists
is the independent path (it is itself checked against the independent contact model in
test_pair_gran_lj_batches.py): forces, torques, energy and pressure of a settled scene agree to
round-off, with one law or a law per type pair and either torque arm; trajectories with grains
moving fast against the base (relisted on their own) and grains falling from far above it (a long
slack) agree to round-off too, on 1 and 2 MPI ranks; bad decks and broken limits stop with errors
that name the argument or the atoms."""

import re

import numpy as np
import pytest

from analysis import engines
from analysis.lammps_files import read_dump, read_sphere_data
from tests.support import hosts

pytestmark = pytest.mark.parametrize("engine", hosts.MODES)

# a small sawtooth scene of the deck (s = 10, width 30, h = 3: 90 grains on 500 base disks)
VARS = dict(s=10, h=3, width=30, cycles=1, equilibrate=0, blocks=1, out=".")
# settled for two cycles with the pair style's contacts, saved at a base minimum
SETTLE = (
    engines.DECK_HEAD
    + """include ${inputs}/scene.lmp
pair_coeff 2 2 ${eps} ${gamma_n} ${gamma_s} ${mu} 0
fix base_motion base vibrate ${A} ${f}
fix integrate grains nve/disc gravity ${g}
run $(2*v_steps_per_cycle)
write_data settled.data nocoeff
"""
)
# the settled scene again, with a third type: half the grains become type 3 when asked
FROM_DATA = """{processors}read_data {data} extra/atom/types 1
pair_style gran/lj arms {arms}
pair_coeff * * ${{eps}} ${{gamma_n}} ${{gamma_s}} ${{mu}}
pair_coeff 2 2 ${{eps}} ${{gamma_n}} ${{gamma_s}} ${{mu}} 0
{retype}group grains type 1 3
group base type 2
timestep ${{dt_used}}
neighbor ${{skin}} bin
neigh_modify delay 0 every 1 check yes
fix base_motion base vibrate ${{A}} ${{f}}
fix integrate grains nve/disc gravity ${{g}}
variable base_fx equal 0.0
variable base_fy equal 0.0
{contacts}compute pe all pe
thermo_style custom step pe press v_base_fx v_base_fy
thermo_modify format float %.17g
{body}"""


def from_data(**parts):
    """The deck of FROM_DATA with its parts filled in."""
    return engines.DECK_HEAD + FROM_DATA.format(**parts)


# grain-base law of type 3: other coefficients than the grains' own
TYPE3 = "set type 1 type/ratio 3 0.5 4711\npair_coeff 2 3 2.0 3.0 4.0 0.3{cut}\n"
FIX = (
    "fix base_contact grains base/contact base_motion{skin}\n"
    "variable base_fx equal f_base_contact[1]\nvariable base_fy equal f_base_contact[2]\n"
)
NO_PAIR = "pair_coeff 1 2 ${eps} ${gamma_n} ${gamma_s} ${mu} 0\n"
# the force on the base as the pair style leaves it: on the base disks
ON_BASE = (
    "compute on_base base reduce sum fx fy\n"
    "variable base_fx equal c_on_base[1]\nvariable base_fy equal c_on_base[2]\n"
)
DUMP = (
    "write_dump all custom state.dump id type x y vx vy omegaz fx fy tqz "
    "modify sort id format float %.17g\n"
)
QUANTITIES = ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz")


@pytest.fixture
def settled(tmp_path, engine):
    engines.run_lammps(SETTLE, tmp_path / "settle", VARS, engine=engine).check()
    return tmp_path / "settle" / "settled.data"


def run(
    tmp_path, engine, name, data, path, body, arms="contact", laws=1, skin="", grid=None, **extra
):
    """The settled scene under 'pair' (the pair style lists the grain-base pairs) or 'fix'."""
    retype = "" if laws == 1 else TYPE3.format(cut=" 0" if path == "fix" else "")
    contacts = NO_PAIR + FIX.format(skin=skin) if path == "fix" else ON_BASE
    processors = f"processors {grid}\n" if grid else ""
    parts = dict(data=data, arms=arms, retype=retype, contacts=contacts, body=body + DUMP)
    deck = from_data(processors=processors, **parts)
    np_ = 2 if grid else 1
    res = engines.run_lammps(deck, tmp_path / name, VARS | extra, engine=engine, ranks=np_).check()
    return read_dump(tmp_path / name / "state.dump"), first_thermo(res.stdout)


def first_thermo(stdout):
    """pe, pressure and the force on the base in the first thermo line of the run (a header
    'Step PotEng Press v_base_fx v_base_fy', right-aligned or not depending on the version)."""
    lines = stdout.splitlines()
    k = next(k for k, l in enumerate(lines) if l.split()[:2] == ["Step", "PotEng"])
    return [float(v) for v in lines[k + 1].split()[1:5]]


def assert_same(a, b, rel):
    """The grains' state and forces (the base's forces differ: the fix leaves them out, fix
    vibrate ignores them)."""
    assert list(a["id"]) == list(b["id"])
    grains = a["type"] != 2
    for k in QUANTITIES:
        x, y = a[k][grains], b[k][grains]
        scale = max(np.abs(x).max(), 1.0)
        assert np.abs(x - y).max() <= rel * scale, (k, np.abs(x - y).max(), scale)


@pytest.mark.parametrize("arms", ["contact", "radius"])
@pytest.mark.parametrize("laws", [1, 2])
def test_same_forces_energy_and_pressure_as_the_pair_style(tmp_path, engine, settled, arms, laws):
    """At the settled state (every bottom grain on the base), to round-off: only the order in
    which a grain's contacts are summed differs."""
    a, ta = run(tmp_path, engine, "pair", settled, "pair", "run 0\n", arms, laws)
    b, tb = run(tmp_path, engine, "fix", settled, "fix", "run 0\n", arms, laws)
    assert_same(a, b, 1e-12)
    grains = a["type"] != 2
    base_force = np.abs(a["fy"][grains]).max()
    assert base_force > 10.0, base_force  # the bed presses on the base: contacts are tested
    (ea, pa, fxa, fya), (eb, pb, fxb, fyb) = ta, tb
    assert eb == pytest.approx(ea, rel=1e-12) and ea > 0
    assert pb == pytest.approx(pa, rel=1e-10)
    # the fix's vector: the force of the grains on the base, the sum over its disks
    assert fya < -100.0  # the bed's weight pushes it down
    assert (fxb, fyb) == pytest.approx((fxa, fya), rel=1e-10, abs=-1e-10 * fya)


def test_same_trajectory_with_grains_relisted(tmp_path, engine, settled):
    """Two cycles from the settled state with a small skin (0.05: grains are listed again on
    their own every few steps, 2 x 400 steps of impacts and sliding): the state agrees with the
    pair style's to round-off growth, where one contact missed for one step would change a
    velocity by about f dt / m = 0.1."""
    a, _ = run(tmp_path, engine, "pair", settled, "pair", "run 800\n")
    b, _ = run(tmp_path, engine, "fix", settled, "fix", "run 800\n", skin=" skin 0.05")
    assert_same(a, b, 1e-7)


FAST = """velocity grains set {vx} {vy} 0.0 sum yes
"""


@pytest.mark.parametrize("vx, vy", [(12.0, 0.0), (0.0, -12.0), (0.0, 12.0)])
def test_fast_grains_against_the_base(tmp_path, engine, settled, vx, vy):
    """Every grain given a velocity of 12 along the base (sliding over the teeth), 12 down into
    it, or thrown up at 12 (most fly far above the base, with a long slack, and fall back on it
    about 5 time units later): 1600 steps agree with the pair style to round-off growth (grown
    to 1e-5 in fast collisions; one contact missed for one step gives 1e-2)."""
    body = FAST.format(vx=vx, vy=vy) + "run 1600\n"
    a, _ = run(tmp_path, engine, "pair", settled, "pair", body)
    b, _ = run(tmp_path, engine, "fix", settled, "fix", body)
    assert_same(a, b, 1e-4)


@pytest.mark.parametrize("grid", ["2 1 1", "1 2 1"])
def test_two_ranks_same_as_one(tmp_path, engine, settled, grid):
    """The base is gathered on every rank; each rank computes its own grains' contacts."""
    a, ta = run(tmp_path, engine, "one", settled, "fix", "run 0\n")
    b, tb = run(tmp_path, engine, "two", settled, "fix", "run 0\n", grid=grid)
    assert_same(a, b, 1e-12)
    assert tb[0] == pytest.approx(ta[0], rel=1e-12)
    c, _ = run(tmp_path, engine, "one_run", settled, "fix", "run 400\n")
    d, _ = run(tmp_path, engine, "two_run", settled, "fix", "run 400\n", grid=grid)
    assert_same(c, d, 1e-8)


BAD = {
    "counted twice": (
        "fix c grains base/contact base_motion\n",
        r"fix base/contact: pair gran/lj also lists type pair 1 2 \(grains and base\): give it "
        r"cutoff 0",
    ),
    "not a vibrate fix": (
        NO_PAIR + "fix c grains base/contact integrate\n",
        r"fix base/contact: integrate is not the ID of a fix vibrate",
    ),
    "no such fix": (
        NO_PAIR + "fix c grains base/contact nothing\n",
        r"fix base/contact: nothing is not the ID of a fix vibrate",
    ),
    "base in the group": (
        NO_PAIR + "fix c all base/contact base_motion\n",
        r"fix base/contact: some atoms are in group all and in the base",
    ),
    "skin": (
        NO_PAIR + "fix c grains base/contact base_motion skin -1\n",
        r"fix base/contact: skin = -1 .*\(0, inf\)",
    ),
    "keyword": (
        NO_PAIR + "fix c grains base/contact base_motion cutoff 1\n",
        r"fix base/contact: unknown keyword cutoff; allowed: skin",
    ),
    "arguments": (NO_PAIR + "fix c grains base/contact\n", r"fix base/contact: expected"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_decks_are_refused(tmp_path, engine, settled, case):
    lines, message = BAD[case]
    deck = from_data(
        processors="", data=settled, arms="contact", retype="", contacts=lines, body="run 1\n"
    )
    res = engines.run_lammps(deck, tmp_path / "bad", VARS, engine=engine)
    assert res.returncode != 0
    assert re.search(message, res.output), res.output[-1500:]


LIMITS = {
    # the grain put into a tooth's tip disk, half a contact diameter from it
    "overlap": (
        "set atom {grain} x {x} y {y}\n",
        r"\[overlap_limit\] fix base/contact: atoms (\d+) and (\d+) at distance",
    ),
    # the grain shot into the tip at 100 (0.5 per step)
    "step": (
        "set atom {grain} x {x} y {y_above} vx 0.0 vy -100.0\n",
        r"\[step_limit\] fix base/contact: atoms (\d+) and (\d+) approach or separate",
    ),
}
ALONE = "group moving id {grain}\ngroup others subtract grains moving\ndelete_atoms group others\n"


@pytest.mark.parametrize("limit", list(LIMITS))
def test_broken_limits_name_the_grain_and_the_disk(tmp_path, engine, settled, limit):
    """One grain left, sent into the highest base disk (a tooth's tip)."""
    atoms = read_sphere_data(settled)
    disks = np.flatnonzero(atoms["type"] == 2)
    tip = disks[np.argmax(atoms["y"][disks])]
    grain = np.flatnonzero(atoms["type"] == 1)[0]
    sigma = atoms["radius"][grain] + atoms["radius"][tip]
    grain_id, tip_x, tip_y = int(atoms["id"][grain]), atoms["x"][tip], atoms["y"][tip]
    line, message = LIMITS[limit]
    place = ALONE + line
    place = place.format(
        grain=grain_id, x=tip_x, y=tip_y + 0.5 * sigma, y_above=tip_y + 0.9 * sigma
    )
    contacts = place + NO_PAIR + FIX.format(skin="")
    deck = from_data(
        processors="", data=settled, arms="contact", retype="", contacts=contacts, body="run 10\n"
    )
    res = engines.run_lammps(deck, tmp_path / "limit", VARS, engine=engine)
    assert res.returncode != 0
    m = re.search(message, res.output)
    assert m, res.output[-1500:]
    assert int(m.group(1)) == grain_id
    assert atoms["type"][atoms["id"] == int(m.group(2))][0] == 2


ENERGY_EVERY_STEP = """variable e equal f_base_contact
fix record all ave/time 1 1 1 v_e file energy.txt format " %.17g"
thermo {thermo}
run 200
"""


def test_energy_on_every_step_it_is_read(tmp_path, engine, settled):
    """The fix's scalar read on every step: tallied with the forces where the step computes pe
    (thermo every step), summed on demand where it does not (thermo every 100): the same."""
    files = {}
    for thermo in (1, 100):
        name = f"thermo{thermo}"
        body = ENERGY_EVERY_STEP.format(thermo=thermo)
        run(tmp_path, engine, name, settled, "fix", body)
        files[thermo] = np.loadtxt(tmp_path / name / "energy.txt", comments="#")
    tallied, on_demand = files[1][:, 1], files[100][:, 1]
    assert len(tallied) == 201 and (tallied > 0).all()
    assert np.abs(on_demand - tallied).max() <= 1e-12 * tallied.max()


def test_a_grain_that_grows_is_listed_again(tmp_path, engine, settled):
    """The base at rest (A = 0) and the bed settled on it; then, between sub-runs without setup
    (run every, pre no), the smallest grain touching the base grows to the largest diameter: its
    partners must be listed again with its new reach, as the pair style's lists (whose cutoff
    already holds the largest grain) find them. The fix's skin, 0.02, is below the growth of its
    contact range (2^(1/6) x 0.05), and the resting grain hardly moves."""
    atoms = read_sphere_data(settled)
    grains = atoms["type"] == 1
    low = np.flatnonzero(grains & (atoms["y"] < np.quantile(atoms["y"][grains], 0.3)))
    grain = int(atoms["id"][low[np.argmin(atoms["radius"][low])]])
    dmax = 2 * atoms["radius"][grains].max()
    assert dmax - 2 * atoms["radius"][atoms["id"] == grain][0] > 0.05
    body = f'run 2000\nrun 400 pre no every 100 "set atom {grain} diameter {dmax:.17g}"\n'
    a, _ = run(tmp_path, engine, "pair", settled, "pair", body, A=0.0)
    b, _ = run(tmp_path, engine, "fix", settled, "fix", body, skin=" skin 0.02", A=0.0)
    assert_same(a, b, 1e-7)


REFUSED = {
    "minimize": ("min_style cg\nminimize 0 1e-8 10 100\n", r"not for energy minimization"),
    "box changes": (
        "fix grow all deform 1 x final 0 31 remap x\nrun 10\n",
        r"the box changes size or shape during the run",
    ),
    "periodic box too narrow": (
        "group keep id <> 1 8\ngroup keep id 400\ngroup away subtract all keep\n"
        "delete_atoms group away\n"
        "change_box all x final 0 1.5 remap units box\nrun 1\n",
        r"the periodic box is 1.5 wide, less than twice a grain's reach",
    ),
}


@pytest.mark.parametrize("case", list(REFUSED))
def test_runs_it_cannot_serve_are_refused(tmp_path, engine, settled, case):
    body, message = REFUSED[case]
    parts = dict(processors="", data=settled, arms="contact", retype="", body=body)
    deck = from_data(contacts=NO_PAIR + FIX.format(skin=""), **parts)
    res = engines.run_lammps(deck, tmp_path / "refused", VARS, engine=engine)
    assert res.returncode != 0
    assert re.search(message, res.output), res.output[-1500:]

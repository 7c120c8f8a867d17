# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Nothing mislabelled, nothing silently ignored (issue 13), on every engine where it applies: a
resumed run is the same physics or stops; unknown or repeated -var names; valid JSON with exact
numbers for any input; output paths; a summary that always says how its run ended and whose run
it is; the same stop rules (and tags) on both engines; degenerate scenes refused or warned."""

import json

import pytest

from analysis import engines, results
from tests.support import scene

LAMMPS_ENGINES = ("launcher", "plugin")
ENGINES = LAMMPS_ENGINES + ("reference",)
TINY = dict(s=10, h=2, width=20, cycles=4, equilibrate=2, blocks=2)


def needs(engine):
    if engines.get(engine).missing():
        pytest.skip(engines.get(engine).missing())


def run(engine, out, args=(), **params):
    """One scene run on an engine, the deck's variables as -var (LAMMPS) or options (kernel)."""
    needs(engine)
    return engines.get(engine).run_scene(params, out, timeout=600, args=args)


def load(path):
    return results.Summary.load(path).data


# ---------------------------------------------------------------------------------------------
# 1. resume: the same physics and scene, or an error naming what differs, before any output


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("first")
    run("launcher", out, **TINY).check()
    return out


@pytest.mark.parametrize(
    "name, value",
    [
        ("s", 5),
        ("width", 21),
        ("tooth_height", 1.5),
        ("A", 0.8),
        ("f", 0.25),
        ("dt", 0.004),
        ("g", 4.0),
        ("gamma_n", 4.0),
        ("mu", 0.4),
        ("arms", "radius"),
        ("seed", 7),
        ("base", "symmetric"),
        ("mirror", "yes"),
        ("step_limit", 0.2),
        ("dmin", 0.8),
    ],
)
def test_resume_with_other_physics_stops_naming_it(first_run, tmp_path, name, value):
    restart = sorted(first_run.glob("restart.*"), key=lambda p: int(p.suffix[1:]))[0]
    res = run(
        "launcher", tmp_path, **dict(TINY, resume="yes", restart_file=restart, **{name: value})
    )
    assert res.returncode != 0
    error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
    assert f" {name} = " in error and "restart" in error, error
    assert not (tmp_path / "summary.json").exists() and not list(tmp_path.glob("restart.*"))


def test_resume_from_the_final_restart_writes_the_same_summary(first_run, tmp_path):
    first = load(first_run / "summary.json")
    final_step = first["steps_per_cycle"] * TINY["cycles"]
    final = first_run / f"restart.{final_step}"
    run("launcher", tmp_path, **dict(TINY, resume="yes", restart_file=final)).check()
    again = load(tmp_path / "summary.json")
    assert again["status"] == "finished" and again["finished"] is True
    assert again["overall"] == first["overall"] and again["levels"] == first["levels"]
    assert again["resumed_from_run"] == first["run_id"] != again["run_id"]
    # the cost of the continued run is its own: no step was left to do
    assert again["steps_done"] == 0 and again["first_step"] == again["step"] == final_step


def test_resume_without_restart_file_says_so(tmp_path):
    res = run("launcher", tmp_path, **dict(TINY, resume="yes"))
    assert res.returncode != 0 and "restart_file = none" in res.output
    assert "resume yes continues" in res.output


# ---------------------------------------------------------------------------------------------
# 3. -var names: unknown ones stop the deck, a repeated one is warned about (the first wins)


@pytest.mark.parametrize("engine", ENGINES)
def test_unknown_variable_stops_listing_the_known_ones(engine, tmp_path):
    res = run(engine, tmp_path, **dict(TINY, cylces=10))
    assert res.returncode != 0
    assert not (tmp_path / "summary.json").exists()
    if engine == "reference":
        assert "unknown option --cylces" in res.stderr
    else:
        error = next(l for l in res.output.splitlines() if l.startswith("ERROR"))
        assert "-var cylces" in error and " cycles " in error and " gamma_n " in error, error


@pytest.mark.parametrize("engine", LAMMPS_ENGINES)
def test_variable_given_twice_is_warned_about(engine, tmp_path):
    res = run(engine, tmp_path, args=("-var", "s", "5"), **TINY).check()
    assert "-var s is given 2 times: LAMMPS keeps the first value (10)" in res.output
    assert load(tmp_path / "summary.json")["parameters"]["s"] == 10


def test_integer_check_says_integer(tmp_path):
    res = run("launcher", tmp_path, **dict(TINY, s="abc"))
    assert res.returncode != 0 and "s = abc is not allowed; it must be an integer in" in res.output


# ---------------------------------------------------------------------------------------------
# 4. JSON: valid for any text, numbers exact

AWKWARD = ["tab\there", 'quote"back\\slash', "ctrl\x01"]
# LAMMPS mangles non-ASCII characters of input lines, not those of -var values
NON_ASCII = "caf\u00e9_\u03c3_\U0001F600"
FLOW_DECK = """variable inputs index {inputs}
include ${{inputs}}/setup.lmp
region box block 0 10 0 10 -0.5 0.5
create_box 1 box
create_atoms 1 single 5 5 0
set type 1 diameter 1.0
pair_style gran/lj
pair_coeff * * 1.0 0.0 0.0 0.0
velocity all set 0.5 0.0 0.0
fix nve all nve
fix two all enforce2d
group grains type 1
fix flow grains flow/strata 10 0.0 1.0 2 equilibrate 0 cycles 2 blocks 1 summary summary.json &
    meta {meta}
run 20
"""


@pytest.mark.parametrize("engine", LAMMPS_ENGINES)
def test_summary_json_is_valid_for_any_meta_value(engine, tmp_path):
    needs(engine)
    meta = " ".join(f"k{i} '{v}'" if '"' in v else f'k{i} "{v}"' for i, v in enumerate(AWKWARD))
    meta += " note ${note}"
    # a byte that is not UTF-8, a 17-digit number, and words that only look like numbers
    meta += ' bad "x\udcffy" exact 0.10000000000000001 big 1e400 hex 0x10 octal 007'
    deck = FLOW_DECK.format(inputs=scene.INPUTS, meta=meta)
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
    p = load(tmp_path / "summary.json")["parameters"]
    assert [p[f"k{i}"] for i in range(len(AWKWARD))] == AWKWARD, output[-500:]
    assert p["note"] == NON_ASCII and p["bad"] == "x\ufffdy"
    assert p["exact"] == 0.1 and p["big"] == "1e400" and p["hex"] == "0x10" and p["octal"] == "007"


@pytest.mark.parametrize("engine", ENGINES)
def test_summary_numbers_read_back_exactly(engine, tmp_path):
    # f = 0.3: N = 667 steps per cycle, dt = 1/(f N) is no short decimal
    run(engine, tmp_path, **dict(TINY, f=0.3, cycles=2, equilibrate=0, blocks=1)).check()
    s = load(tmp_path / "summary.json")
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


# ---------------------------------------------------------------------------------------------
# 5. output paths: nested missing directories are made; LAMMPS refuses spaces up front


@pytest.mark.parametrize("engine", ENGINES)
def test_nested_missing_output_directory_is_created(engine, tmp_path):
    out = tmp_path / "a" / "b" / "c"
    params = dict(TINY, cycles=2, equilibrate=0, blocks=1)
    if engine == "reference":
        res = engines.get("reference").run_scene(params, out)
    else:
        needs(engine)
        v = {"inputs": str(scene.INPUTS), "out": str(out), **params}
        res = engines.run_lammps(scene.DECK, tmp_path, variables=v, engine=engine)
    res.check()
    assert load(out / "summary.json")["finished"] is True


@pytest.mark.parametrize("engine", LAMMPS_ENGINES)
def test_output_path_with_spaces_is_refused_before_anything_is_made(engine, tmp_path):
    needs(engine)
    v = {"inputs": str(scene.INPUTS), "out": "runs/x y/z", **TINY}
    res = engines.run_lammps(scene.DECK, tmp_path, variables=v, engine=engine)
    assert res.returncode != 0
    assert "out = 'runs/x y/z' is not allowed; it must be a path without spaces" in res.output
    assert not (tmp_path / "runs").exists()


def test_kernel_takes_output_paths_with_spaces(tmp_path):
    out = tmp_path / "x y" / "z"
    run("reference", out, **dict(TINY, cycles=2, equilibrate=0, blocks=1)).check()
    assert load(out / "summary.json")["finished"] is True


# ---------------------------------------------------------------------------------------------
# 6, 7. how a run ended: finished or stopped with a tag, on both engines alike; never another
# run's summary

# the default scene at f = 2.0, dt = 0.005: an impact no step of 0.005 resolves
UNSTABLE = dict(f=2.0, cycles=10, equilibrate=2, blocks=8)


@pytest.mark.parametrize("engine", ENGINES)
def test_unstable_run_stops_with_a_tag_and_says_so(engine, tmp_path):
    needs(engine)
    stale = {
        "engine": "old",
        "status": "finished",
        "finished": True,
        "blocks_done": 8,
        "blocks": 8,
        "overall": {"v": 0.1, "err": 0.01, "block_values": []},
        "levels": [],
    }
    tmp_path.mkdir(exist_ok=True)
    (tmp_path / "summary.json").write_text(json.dumps(stale))
    res = run(engine, tmp_path, **UNSTABLE)
    assert res.returncode != 0
    assert any(l.startswith("ERROR: [step_limit] ") for l in res.output.splitlines()), res.output[
        -2000:
    ]
    s = load(tmp_path / "summary.json")
    assert s["engine"] != "old" and s["status"] == "stopped" and s["finished"] is False
    assert s["stop"]["tag"] == "step_limit" and "step_limit" in s["stop"]["message"]
    assert s["blocks_done"] < s["blocks"] == 8


@pytest.mark.parametrize("engine", ENGINES)
def test_step_limit_zero_disables_the_stop(engine, tmp_path):
    res = run(engine, tmp_path, **dict(UNSTABLE, cycles=6, blocks=4, step_limit=0))
    s = load(tmp_path / "summary.json")
    assert s["status"] != "running" and "[step_limit]" not in res.output
    assert s["stop"] is None or s["stop"]["tag"] != "step_limit", s["stop"]


@pytest.mark.parametrize("engine", ENGINES)
def test_finished_runs_have_their_own_id(engine, tmp_path):
    ids = []
    for k in range(2):
        run(engine, tmp_path / str(k), **TINY).check()
        s = load(tmp_path / str(k) / "summary.json")
        assert s["status"] == "finished" and s["finished"] is True and s["stop"] is None
        assert s["cycles"] == TINY["cycles"] and s["blocks_done"] == TINY["blocks"]
        ids.append(s["run_id"])
    assert ids[0] != ids[1]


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
        run(engine, tmp_path / engine, **TINY, skin=0.5).check()
        s[engine] = load(tmp_path / engine / "summary.json")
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


def test_deck_that_ends_before_the_last_block_says_incomplete(tmp_path):
    deck = scene.deck_text().replace(scene.RUN_LINE, "run $(3*v_steps_per_cycle)")
    (tmp_path / "in.deck").write_text(deck)
    v = {"inputs": str(scene.INPUTS), "out": str(tmp_path), **TINY}
    engines.run_lammps(tmp_path / "in.deck", tmp_path, variables=v).check()
    s = load(tmp_path / "summary.json")
    assert s["status"] == "stopped" and s["stop"]["tag"] == "incomplete"
    assert s["blocks_done"] == 1 and s["finished"] is False


# ---------------------------------------------------------------------------------------------
# 8. degenerate scenes


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize(
    "params, words",
    [
        (dict(width=1, s=20), "narrower than a base disk"),
        (dict(width=20, s=10, base_spacing=1.3), "fall between"),
        (dict(width=20, base="flat", base_spacing=1.5), "fall between"),
    ],
)
def test_degenerate_base_is_refused(engine, tmp_path, params, words):
    res = run(engine, tmp_path, **dict(TINY, **params))
    assert res.returncode != 0 and words in res.output, res.output[-1000:]
    assert not (tmp_path / "summary.json").exists()


@pytest.mark.parametrize("engine", ENGINES)
def test_teeth_narrower_than_a_grain_are_warned_about(engine, tmp_path):
    res = run(
        engine,
        tmp_path,
        **dict(TINY, width=20, s=40, base_d=0.2, cycles=2, equilibrate=0, blocks=1),
    ).check()
    assert "cannot enter the valleys" in res.output

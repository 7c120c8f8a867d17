# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""One vocabulary (docs/glossary.md): every option of `sawtooth-ref --help` that is also a deck
variable of inputs/parameters.lmp has the same name, the same default and the same allowed range
(both engines probed at every bound), and both engines put the top of the box at the same height;
the options of only one engine are listed here, each with the reason."""

import json
import math
import re
import subprocess

import pytest

from analysis import engines, parameters

DECK_DEFAULTS = {name: str(spec.default) for name, spec in parameters.SPECS.items()}

KERNEL_ONLY = {
    "steps": "a plain run of N steps without measuring, for the cross-checks (LAMMPS: 'run N')",
    "y_top": "the height above which a grain is lost; the deck derives its box from the scene",
    "from_data": "start from a LAMMPS data file (LAMMPS: read_data in a deck of its own)",
    "write_data": "write the final state as a LAMMPS data file (LAMMPS: write_data)",
    "dump_forces": "write forces and torques (LAMMPS: write_dump ... fx fy tqz)",
    "trajectory": "a trajectory file of the kernel's own layout (the deck: dump_every)",
    "every": "steps between trajectory frames of --trajectory",
}
DECK_ONLY = {
    "dump_every": "LAMMPS trajectory dumps (the kernel: --trajectory and --every)",
    "dump_start": "first cycle of the LAMMPS trajectory dumps",
    "dump_base": "the base disks in the LAMMPS trajectory dumps too",
    "restart_every": "LAMMPS restart files; the kernel does not restart",
    "restarts": "which LAMMPS restart files are written and kept",
    "resume": "continue a LAMMPS run from a restart file; the kernel does not restart",
    "restart_file": "the restart file resume reads",
    "thermo_cycles": "LAMMPS progress lines; the kernel reports its progress at a fixed heartbeat",
}


def kernel_options() -> dict:
    """name -> (default as printed, allowed) from `sawtooth-ref --help`."""
    exe = [engines.get("reference").executable()]
    text = subprocess.run(
        exe + ["--help"], capture_output=True, text=True, check=True, timeout=60
    ).stdout
    options = {
        m.group(1): (m.group(2), m.group(3))
        for m in re.finditer(r"^\s+--(\w+)\s+\[(.*?)\]\s+(.*)$", text, re.M)
    }
    assert len(options) > 20, f"no option table in sawtooth-ref --help:\n{text}"
    return options


def same_default(kernel: str, allowed: str, deck: str) -> bool:
    kernel = kernel.strip('"')
    if kernel == "null" and "or auto" in allowed:  # an unset optional value is "auto"
        kernel = "auto"
    try:
        return float(kernel) == float(deck)
    except ValueError:
        return kernel == deck


def test_every_shared_name_has_the_same_default():
    options = kernel_options()
    shared = sorted(set(options) & set(DECK_DEFAULTS))
    assert len(shared) >= 30, shared
    differ = {
        n: (options[n][0], DECK_DEFAULTS[n])
        for n in shared
        if not same_default(options[n][0], options[n][1], DECK_DEFAULTS[n])
    }
    assert not differ, f"kernel default vs deck default: {differ}"


def test_names_of_one_engine_only_are_the_listed_ones():
    options = kernel_options()
    assert set(options) - set(DECK_DEFAULTS) == set(KERNEL_ONLY)
    assert set(DECK_DEFAULTS) - set(options) == set(DECK_ONLY)


@pytest.mark.parametrize(
    "kernel, allowed, deck, same",
    [
        ("0.6", "skin > 0", "0.6", True),
        ("1", "A >= 0", "1.0", True),
        ("0.3", "skin > 0", "0.6", False),
        ('"yes"', "yes | no", "yes", True),
        ("null", "a positive integer or auto", "auto", True),
        ("null", "a file name", "auto", False),
    ],
)
def test_default_comparison_can_fail(kernel, allowed, deck, same):
    assert same_default(kernel, allowed, deck) == same


# -- allowed ranges ------------------------------------------------------------------------------

_KERNEL_RANGE = re.compile(r"^(an integer|a real number) in ([\[(])([^,]+), ([^\])]+)([\])])")
KIND = {"an integer": "int", "a real number": "real"}


def kernel_range(allowed: str):
    """(kind, low, high, low_open, high_open) of a kernel option's allowed column, or
    ("choice", words) for a choice, or None for a file name."""
    m = _KERNEL_RANGE.match(allowed)
    if m:
        return (KIND[m.group(1)], float(m.group(3)), float(m.group(4))) + (
            m.group(2) == "(",
            m.group(5) == ")",
        )
    if " | " in allowed or re.fullmatch(r"\w+", allowed):
        return ("choice", tuple(sorted(allowed.split(" | "))))
    return None


def deck_range(spec):
    """The same tuple from the deck's check_variable rule (analysis.parameters.SPECS)."""
    if spec.type == "choice":
        return ("choice", tuple(sorted(spec.choices)))
    if spec.type in ("int", "real"):
        return (spec.type, spec.low, spec.high, spec.low_open, spec.high_open)
    return None


def test_every_shared_name_has_the_same_range():
    options = kernel_options()
    shared = sorted(set(options) & set(parameters.SPECS))
    ranged = [n for n in shared if deck_range(parameters.SPECS[n]) is not None]
    assert len(ranged) >= 30, ranged
    differ = {
        n: (options[n][1], parameters.SPECS[n].describe())
        for n in ranged
        if kernel_range(options[n][1]) != deck_range(parameters.SPECS[n])
    }
    assert not differ, f"kernel allowed vs deck allowed: {differ}"


@pytest.mark.parametrize(
    "allowed, parsed",
    [
        ("an integer in [1, 100000]; number of teeth", ("int", 1.0, 100000.0, False, False)),
        ("a real number in (0, 1]; and dmin <= dmax", ("real", 0.0, 1.0, True, False)),
        ("a real number in [0, inf)", ("real", 0.0, math.inf, False, True)),
        ("an integer in [1, 100000] or auto", ("int", 1.0, 100000.0, False, False)),
        ("yes | no", ("choice", ("no", "yes"))),
        ("a file name", None),
    ],
)
def test_range_reading(allowed, parsed):
    assert kernel_range(allowed) == parsed


def numeric_shared():
    """The deck's checked numbers that the kernel shares (every deck variable not in DECK_ONLY)."""
    return sorted(
        n
        for n, spec in parameters.SPECS.items()
        if spec.type in ("int", "real") and n not in DECK_ONLY
    )


# Other values a probe sets so that only the probed rule decides (the deck's derived checks: a
# tooth at least a base disk wide, dmin <= dmax).
COMPANIONS = {"s": {"base": "flat"}, "width": {"s": 1}, "dmax": {"dmin": 1e-6}}


def probes():
    """(name, value, accepted) just inside and just outside every finite bound of every shared
    number, from the deck's rules."""
    out = []
    for name in numeric_shared():
        spec = parameters.SPECS[name]
        step = 1 if spec.type == "int" else 1e-6
        for bound, is_open, inward in (
            (spec.low, spec.low_open, +1),
            (spec.high, spec.high_open, -1),
        ):
            if math.isinf(bound):
                continue
            if spec.type == "int":
                bound = int(bound)
            inside, outside = (
                (bound + inward * step, bound) if is_open else (bound, bound - inward * step)
            )
            out += [(name, inside, True), (name, outside, False)]
    return out


def range_named(message):
    """(low, high, low_open, high_open) of the first interval an error message names."""
    m = re.search(r" in ([\[(])([^,]+), ([^\])]+)([\])])", message)
    assert m, f"no allowed range in: {message}"
    return float(m.group(2)), float(m.group(3)), m.group(1) == "(", m.group(4) == ")"


def text(value):
    return f"{value:.17g}" if isinstance(value, float) else str(value)


# In the range, refused for a scene built on the grid, in the same words by both engines: g = 0
# (Gamma and the top of the box divide by g; the kernel takes g = 0 from a data file)
SCENE_REFUSES = {("g", 0.0): "a scene built on the grid needs g > 0 for the top of its box"}


@pytest.mark.parametrize("name, value, accepted", probes())
def test_kernel_refuses_outside_the_range(name, value, accepted):
    words = [f"--{k}={text(v)}" for k, v in {**COMPANIONS.get(name, {}), name: value}.items()]
    run = subprocess.run(
        [engines.get("reference").executable(), *words, "--help"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    if accepted:
        assert run.returncode == 0, run.stderr
    else:
        assert run.returncode != 0
        assert f"option --{name}: value '{text(value)}' is out of range" in run.stderr, run.stderr
        assert range_named(run.stderr) == deck_range(parameters.SPECS[name])[1:], run.stderr


@pytest.mark.parametrize("name, value, accepted", probes())
def test_deck_refuses_outside_the_range(tmp_path, name, value, accepted):
    run = engines.run_lammps(
        f"include {parameters.PARAMETERS}\n",
        tmp_path,
        {k: text(v) for k, v in {**COMPANIONS.get(name, {}), name: value}.items()},
        timeout=120,
    )
    if (name, value) in SCENE_REFUSES:
        assert run.returncode != 0 and f"{name} = " in run.ending.message, run.ending.message
        assert SCENE_REFUSES[(name, value)] in run.ending.message, run.ending.message
    elif accepted:
        # the variable's own rule lets it through; a derived quantity (checked 'from' the
        # variables that make it, with the other defaults) may still refuse the combination
        assert run.ending.ok or " (from " in run.ending.message, run.ending.message
        assert f"Deck variable: {name} = " not in run.ending.message, run.ending.message
    else:
        assert run.returncode != 0
        message = run.ending.message
        assert f"{name} = " in message and "is not allowed" in message, message
        assert range_named(message) == deck_range(parameters.SPECS[name])[1:], message


@pytest.mark.parametrize("name, value", SCENE_REFUSES)
def test_kernel_refuses_a_grid_scene_the_deck_refuses(tmp_path, name, value):
    run = engines.get("reference").run_scene(
        {name: value, "cycles": 2, "equilibrate": 0, "blocks": 1}, tmp_path
    )
    assert run.returncode == 2 and f"option --{name}: value '{text(value)}'" in run.output
    assert SCENE_REFUSES[(name, value)] in run.output, run.output
    assert not (tmp_path / "summary.json").exists()


# -- the top of the box --------------------------------------------------------------------------


def flight_top(H, A, h, f, g):
    """docs/glossary.md: the base's highest point H + 2A, the initial bed h rows grown threefold,
    and the height (2v)^2/(2g) a grain leaving at twice the base's peak speed v = 2 pi f A rises,
    plus 20 sigma of margin."""
    v = 2 * math.pi * f * A
    return H + 2 * A + 3 * h + (2 * v) ** 2 / (2 * g) + 20


TOP_POINTS = [
    dict(h=4, f=0.5, A=1.0, g=5.0),
    dict(h=10, f=2.0, A=1.0, g=5.0),
    dict(h=1, f=0.25, A=0.5, g=2.0),
    dict(h=6, f=1.0, A=0.0, g=9.81),
    dict(h=3, f=0.8, A=2.0, g=0.5),
]
SMALL_SCENE = dict(s=5, width=10, tooth_height=1.5, cycles=1, equilibrate=0, blocks=1)


@pytest.mark.parametrize(
    "point", TOP_POINTS, ids=lambda p: ",".join(f"{k}={v}" for k, v in p.items())
)
def test_both_engines_put_the_top_of_the_box_at_the_same_height(tmp_path, point):
    params = {**SMALL_SCENE, **point}
    expected = flight_top(params["tooth_height"], point["A"], point["h"], point["f"], point["g"])
    engines.get("reference").run_scene(params, tmp_path / "kernel").check()
    kernel_top = json.loads((tmp_path / "kernel" / "summary.json").read_text())["box"]["yhi"]
    deck = (
        f"variable inputs index {engines.INPUTS}\n"
        "include ${inputs}/setup.lmp\ninclude ${inputs}/parameters.lmp\n"
        "include ${inputs}/scene.lmp\n"
        'print "box_top $(yhi:%.17g)"\n'
    )
    run = engines.run_lammps(deck, tmp_path / "deck", {k: v for k, v in params.items()}).check()
    deck_top = float(re.search(r"^box_top (\S+)$", run.stdout, re.M).group(1))
    assert kernel_top == pytest.approx(expected, rel=1e-12)
    assert deck_top == pytest.approx(expected, rel=1e-12)

# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The values of a sweep: deck values in their canonical form, START:STOP:STEP ranges and comma
lists, NAME=VALUE assignments, and the checks made before anything is started or created (each
a UsageError: reported, exit status 2)."""

import math
import re
import subprocess

from analysis import engines, model, parameters

RESERVED = {
    "out": "every point gets its own directory under --out",
    "resume": "points are restarted by the sweep itself",
    "restart_file": "points are restarted by the sweep itself",
}
EXIT_BAD_INPUT = 2
# characters LAMMPS cannot take in a value or a path (-var NAME VALUE, the partition decks)
UNSAFE = "\"'$&#{}"


# the numbers the engines take (ENGINE_CONTRACT.md section 6): integers in decimal digits only
# (no 0x10, 2.0, 2e1 or 1_000), reals in decimal or exponent notation
INTEGER = re.compile(r"[+-]?[0-9]+")
REAL = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?")
# the limits of the derived quantities, as both engines check them
STEPS_PER_CYCLE = (2, 1e9)
RUN_STEPS = 2**31 - 1  # LAMMPS's `run` takes fewer steps than this
BOX_HEIGHT = 1e9
BASE_DISKS = 1e7


class UsageError(Exception):
    """Bad input: reported, exit status 2, nothing started."""


def _number(text, pattern=REAL):
    """The value of a number written as the engines take it, or None (finite values only)."""
    if not pattern.fullmatch(text):
        return None
    x = float(text)
    return x if math.isfinite(x) else None


def canonical(spec: parameters.Spec, raw: str) -> str:
    """The value as it is passed to the engine; UsageError if the deck would reject it."""
    raw = raw.strip()
    if not raw or any(c.isspace() for c in raw) or any(c in raw for c in UNSAFE):
        raise UsageError(f"{spec.name} = {raw!r}: not a valid value")
    if spec.type is None:
        return raw
    if spec.type == "choice":
        if raw not in spec.choices:
            raise UsageError(f"{spec.name} = {raw}: must be {spec.describe()}")
        return raw
    if spec.type == "int":
        if not INTEGER.fullmatch(raw):
            if raw == spec.text:  # a default that is no number: nlevels auto
                return raw
            raise UsageError(
                f"{spec.name} = {raw}: not a decimal integer; {spec.name} must be "
                f"{spec.describe()}"
            )
        x = int(raw)
        value = str(x)
    else:
        x = _number(raw)
        if x is None:
            if raw == spec.text:
                return raw
            raise UsageError(
                f"{spec.name} = {raw}: not a number; {spec.name} must be {spec.describe()}"
            )
        value = f"{x:.12g}"
    below = x < spec.low or (spec.low_open and x == spec.low)
    above = x > spec.high or (spec.high_open and x == spec.high)
    if below or above:
        raise UsageError(f"{spec.name} = {raw}: must be {spec.describe()}")
    return value


def parse_values(spec: parameters.Spec, text: str) -> list:
    """START:STOP:STEP (inclusive) or a comma list -> canonical values (UsageError if bad)."""
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise UsageError(f"{spec.name}={text}: a range is START:STOP:STEP")
        integers = spec.type == "int"
        nums = [_number(p.strip(), INTEGER if integers else REAL) for p in parts]
        if any(n is None for n in nums):
            bad = [p for p, n in zip(parts, nums) if n is None]
            what = "not a decimal integer" if integers else "not a number"
            raise UsageError(f"{spec.name}={text}: {what}: {', '.join(map(repr, bad))}")
        start, stop, step = (int(n) for n in nums) if integers else nums
        if step == 0:
            raise UsageError(f"{spec.name}={text}: the step must not be zero")
        n = math.floor((stop - start) / step + 1e-9)
        if n < 0:
            raise UsageError(
                f"{spec.name}={text}: empty range (from {parts[0]} to {parts[1]} "
                f"in steps of {parts[2]} gives no value)"
            )
        if n > 100000:
            raise UsageError(f"{spec.name}={text}: {n + 1} values: too many")
        values = [canonical(spec, str(start + k * step)) for k in range(n + 1)]
    else:
        items = text.split(",")
        if any(not it.strip() for it in items):
            raise UsageError(f"{spec.name}={text}: empty value in the list")
        values = [canonical(spec, it) for it in items]
    seen = []
    for v in values:
        if v in seen:
            raise UsageError(f"{spec.name}={text}: the value {v} appears twice")
        seen.append(v)
    return values


def assignments(items, what, specs=parameters.SPECS) -> list:
    """NAME=VALUE words (of --grid or --set, named by what) -> [(name, value text)], each name a
    deck variable the sweep may set."""
    out = []
    for item in items:
        if "=" not in item:
            raise UsageError(f"{what} {item!r}: expected NAME=VALUE")
        name, text = item.split("=", 1)
        name = name.strip()
        if name in RESERVED:
            raise UsageError(f"{what} {name}: not a sweep variable ({RESERVED[name]})")
        if name not in specs:
            raise UsageError(
                f"{what} {name}: unknown deck variable (the variables of "
                f"inputs/parameters.lmp: {', '.join(sorted(specs))})"
            )
        if not text.strip():
            raise UsageError(f"{what} {name}: no value given")
        out.append((name, text.strip()))
    return out


def check_out(out):
    """UsageError unless LAMMPS can take the sweep directory's path."""
    text = str(out)
    if any(c.isspace() for c in text) or any(c in text for c in UNSAFE):
        raise UsageError(
            f"--out {text!r}: LAMMPS cannot take a path with spaces, quotes, "
            "'$', '&', '#' or braces"
        )


def _named(values, names):
    """'f = 0.5, dt = 1e-12': the variables as the user writes them."""
    return ", ".join(f"{n} = {float(values[n]):.12g}" for n in names)


def check_point(params, defaults=None):
    """UsageError unless the engines would take the point (its parameters over the deck's
    defaults), each derived quantity checked as ENGINE_CONTRACT.md section 6 does, naming the
    variables that make it: equilibrate < cycles, blocks dividing cycles - equilibrate, steps per
    cycle round(1/(f dt)) in [2, 1e9], cycles x steps per cycle below 2^31 - 1, the box height
    below 1e9 and the base below 1e7 disks."""
    v = {**(defaults or parameters.defaults()), **params}
    cycles, equilibrate, blocks = (int(v[k]) for k in ("cycles", "equilibrate", "blocks"))
    if equilibrate >= cycles:
        raise UsageError(f"equilibrate = {equilibrate} must be smaller than cycles = {cycles}")
    if (cycles - equilibrate) % blocks:
        raise UsageError(
            f"blocks = {blocks} does not divide cycles - equilibrate = {cycles} - "
            f"{equilibrate} = {cycles - equilibrate}: choose blocks among its "
            "divisors"
        )
    steps = parameters.cycle_steps(v["f"], v["dt"])
    low, high = STEPS_PER_CYCLE
    if not low <= steps <= high:
        raise UsageError(
            f"{_named(v, ('f', 'dt'))}: round(1/(f dt)) = {steps:.4g} steps per cycle, "
            f"which must be in [{low}, {high:g}]"
        )
    if cycles * steps >= RUN_STEPS:
        raise UsageError(
            f"{_named(v, ('cycles', 'f', 'dt'))}: cycles x steps per cycle = {cycles} x "
            f"{int(steps)} = {cycles * int(steps)} steps, which must be below {RUN_STEPS} "
            "(LAMMPS's run limit; the kernel keeps it too)"
        )
    height = parameters.box_height(v)
    if not height < BOX_HEIGHT:
        raise UsageError(
            f"{_named(v, ('h', 'A', 'f', 'g', 'tooth_height'))}: the box would be {height:.4g} "
            f"high, which must be finite and below {BOX_HEIGHT:g}"
        )
    disks = model.base_disk_count(v)
    if not disks < BASE_DISKS:
        raise UsageError(
            f"{_named(v, ('width', 's', 'base_spacing'))}: the base would have {disks:.4g} "
            f"disks, which must be below {BASE_DISKS:g}"
        )


def check_engine(engine: engines.Engine, names=()):
    """UsageError unless the engine is built here (and the kernel has an option for each name)."""
    try:
        why = engine.missing()
    except FileNotFoundError as e:
        raise UsageError(str(e))
    if not engine.is_lammps:
        if why:
            raise UsageError(f"{why}: build sawtooth-ref or choose another --engine")
        try:
            options = engine.options()
        except (OSError, subprocess.SubprocessError) as e:
            raise UsageError(f"reference kernel {engines.paths()['reference']} does not run: {e}")
        missing = [n for n in names if n not in options and n.replace("_", "-") not in options]
        if options and missing:
            raise UsageError(
                f"the reference kernel has no option for {', '.join(missing)} "
                f"(sawtooth-ref --help lists its options)"
            )
        return
    if why:
        raise UsageError(why)

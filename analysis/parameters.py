# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The deck's variables, read from inputs/parameters.lmp: names, defaults, types and ranges (from
its check_variable lines), and the protocol quantities derived from them as the deck derives
them. Python never repeats a paper default or N = round(1/(f dt)): it asks this module."""

import functools
import math
import re
from dataclasses import dataclass
from pathlib import Path

from analysis.paths import INPUTS

PARAMETERS = INPUTS / "parameters.lmp"


@dataclass(frozen=True)
class Spec:
    """A deck variable: its default (typed: int, float or str), the type and range or choices of
    its check_variable rule (type None: unchecked), and the comment of its `variable` line."""

    name: str
    default: object
    type: str = None  # None | "int" | "real" | "choice"
    low: float = -math.inf
    high: float = math.inf
    choices: tuple = ()
    doc: str = ""
    low_open: bool = False
    high_open: bool = False
    text: str = ""  # the default exactly as the deck writes it

    def describe(self) -> str:
        if self.type == "choice":
            return "one of " + ", ".join(self.choices)
        if self.type in ("int", "real"):
            lo = "-inf" if self.low == -math.inf else f"{self.low:g}"
            hi = "inf" if self.high == math.inf else f"{self.high:g}"
            word = "an integer" if self.type == "int" else "a real number"
            left, right = "(" if self.low_open else "[", ")" if self.high_open else "]"
            return f"{word} in {left}{lo}, {hi}{right}"
        return "any value"


def deck_commands(text):
    """The commands of a deck: comments dropped, '&' continuation lines joined."""
    commands, current = [], ""
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].rstrip()
        if line.endswith("&"):
            current += line[:-1] + " "
            continue
        current += line
        if current.strip():
            commands.append(current.strip())
        current = ""
    if current.strip():
        commands.append(current.strip())
    return commands


_RANGE = re.compile(r"^([\[(])\s*([^,]+)\s*,\s*([^\])]+)\s*([\])])$")
_VARIABLE = re.compile(r"^variable\s+(\w+)\s+index\s+(\S+)\s*(?:#\s*(.*))?$")


def _bound(text):
    t = text.strip().lower()
    if t in ("inf", "+inf"):
        return math.inf
    if t == "-inf":
        return -math.inf
    return float(t)


def _typed(rule, text):
    """The default as a number where the rule says it is one (nlevels auto stays a string)."""
    try:
        if rule == "int":
            return int(text)
        if rule == "real":
            return float(text)
    except ValueError:
        pass
    return text


@functools.lru_cache(maxsize=None)
def read_specs(path=PARAMETERS) -> dict:
    """NAME -> Spec for every `variable NAME index VALUE` of a parameters deck, with the first
    check_variable rule naming it (also those inside `if` commands). When the default itself does
    not satisfy a rule (nlevels: auto or an integer), the default stays allowed."""
    text = Path(path).read_text()
    found = {}
    for line in text.splitlines():
        m = _VARIABLE.match(line.strip())
        if m and m.group(1) not in found:
            found[m.group(1)] = {
                "name": m.group(1),
                "text": m.group(2),
                "doc": (m.group(3) or "").strip(),
            }
    for cmd in deck_commands(text):
        for m in re.finditer(r"check_variable\s+([^\"]+)", cmd):
            words = m.group(1).split()
            for i in range(0, len(words) - 2, 3):
                name, rule, arg = words[i : i + 3]
                spec = found.get(name)
                if spec is None or "type" in spec:
                    continue
                if rule == "choice":
                    spec.update(type="choice", choices=tuple(arg.split(",")))
                elif rule in ("int", "real"):
                    r = _RANGE.match(arg)
                    if r:
                        spec.update(
                            type=rule,
                            low=_bound(r.group(2)),
                            high=_bound(r.group(3)),
                            low_open=r.group(1) == "(",
                            high_open=r.group(4) == ")",
                        )
    return {name: Spec(default=_typed(s.get("type"), s["text"]), **s) for name, s in found.items()}


SPECS = read_specs()
# The deck variable and the value by which a run writes no restart files, (NAME, VALUE): the
# sweeps, the API and the movie pass it to the LAMMPS engines (nothing resumes their runs; the
# kernel writes no restart files). The one place that names it.
NO_RESTARTS = ("restarts", "none")
# the scene of the demo and of error_vs_runtime: fewer, wider teeth than the deck's default
DEMO_TEETH = 10


def no_restarts(engine) -> dict:
    """{NAME: VALUE} asking an engine (an engines.Engine) for no restart files, or {} where the
    engine writes none or the decks have no such variable (NO_RESTARTS)."""
    if NO_RESTARTS is None or not engine.is_lammps:
        return {}
    name, value = NO_RESTARTS
    return {name: value}


def defaults() -> dict:
    """NAME -> the deck's default value (typed)."""
    return {name: spec.default for name, spec in SPECS.items()}


def cycle_steps(f, dt) -> float:
    """round(1/(f dt)) as the deck computes it, before any check: a float, inf where f dt
    underflows to zero. Halves round up, as LAMMPS's round()."""
    product = float(f) * float(dt)
    return math.floor(1.0 / product + 0.5) if product > 0 else math.inf


def steps_per_cycle(f, dt) -> int:
    """Steps of one base cycle, N = round(1/(f dt)) and at least 1: the deck (and the kernel)
    adjust the step so that a cycle is whole steps."""
    return max(1, int(cycle_steps(f, dt)))


def dt_used(f, dt) -> float:
    """The step a run actually takes: 1/(f N)."""
    return 1.0 / (float(f) * steps_per_cycle(f, dt))


def box_height(values: dict) -> float:
    """Height of the scene's box (inputs/scene.lmp): from below the base disks to the teeth, the
    base's stroke, the layer, twice its throw at the base's top speed and a margin."""
    v = {k: float(values[k]) for k in ("tooth_height", "A", "h", "f", "g", "base_d")}
    speed = 2 * math.pi * v["f"] * v["A"]  # products, not powers: an overflow is inf, no error
    throw = 2 * speed * speed / v["g"] if v["g"] > 0 else math.inf
    top = v["tooth_height"] + 2 * v["A"] + 3 * v["h"] + throw + 20
    return top + v["base_d"] + 0.5

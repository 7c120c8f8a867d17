# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""fix flow/strata's summary.json (written with nlohmann-json) on the launcher and in every PLUGIN
host: each computed double reads back as the value the fix itself reports to LAMMPS (printed
with 17 digits), non-finite values as null, whole numbers as integers, meta values as the numbers
they spell or as strings, and the file is pure ASCII whatever the meta values hold."""

import json
import math

import pytest

from analysis import engines
from analysis.engines import DECK_HEAD
from tests.support import hosts

NLEVELS = 8
COLUMNS = ("z", "count", "v", "err", "density")  # f_strata[l][1..5]
SCENE = (
    DECK_HEAD + "include ${inputs}/scene.lmp\ninclude ${inputs}/dynamics.lmp\n"
    "include ${inputs}/measure.lmp\nrun ${nsteps}\n"
    'print "OVERALL $(f_strata[1]:%.17g) $(f_strata[2]:%.17g) $(dt:%.17g)"\n'
    + "".join(
        f'print "LEVEL {l} '
        + " ".join(f"$(f_strata[{l}][{c}]:%.17g)" for c in range(1, len(COLUMNS) + 1))
        + '"\n'
        for l in range(1, NLEVELS + 1)
    )
)
# f = 0.3: N = 667 steps per cycle, so dt = 1/(f N) is no short decimal
SCENE_VARS = dict(
    s=10, h=2, width=20, f=0.3, cycles=4, equilibrate=2, blocks=2, nlevels=NLEVELS, out="."
)


def printed(output, tag):
    """The numbers of the lines the deck printed with this tag, as Python reads %.17g."""
    return [
        [float(w) for w in line.split()[1:]]
        for line in output.splitlines()
        if line.startswith(tag + " ")
    ]


def same(written, value):
    """A summary value against the fix's own: null exactly where that is not finite."""
    return written is None if not math.isfinite(value) else written == value


@pytest.mark.parametrize("engine", hosts.MODES)
def test_every_number_reads_back_as_the_fix_has_it(engine, tmp_path):
    res = engines.run_lammps(SCENE, tmp_path, variables=SCENE_VARS, engine=engine).check()
    summary = json.loads((tmp_path / "summary.json").read_bytes().decode("ascii"))
    [[v, err, dt]] = printed(res.stdout, "OVERALL")
    assert summary["overall"]["v"] == v and same(summary["overall"]["err"], err)
    assert summary["dt_used"] == dt == 1.0 / (0.3 * 667)
    levels = printed(res.stdout, "LEVEL")
    assert len(levels) == len(summary["levels"]) == NLEVELS
    long_numbers = 0
    for row, level in zip(levels, summary["levels"]):
        l, values = int(row[0]), dict(zip(COLUMNS, row[1:]))
        assert level["level"] == l - 1
        if level["blocks_used"] == 0:  # the fix reports 0, the summary says there is no value
            values["v"] = math.nan
        for key, value in values.items():
            assert same(level[key], value), (l, key, level[key], value)
            # a whole number is written as the integer (as sawtooth-ref writes it)
            assert isinstance(level[key], int) == (
                math.isfinite(value) and value == math.trunc(value)
            ), (l, key, level[key])
            long_numbers += math.isfinite(value) and len(repr(value)) > 12
    assert long_numbers >= 4  # the comparison saw doubles that need many digits


# a lone grain moving at 1/3: one block, so the overall error is NaN (written null)
META_DECK = """include ${{inputs}}/setup.lmp
region box block 0 10 0 10 -0.5 0.5
create_box 1 box
create_atoms 1 single 5 5 0
set type 1 diameter 1.0
pair_style gran/lj
pair_coeff * * 1.0 0.0 0.0 0.0
velocity all set $(1/3:%.17g) 0.0 0.0
fix nve all nve
fix two all enforce2d
group grains type 1
fix flow grains flow/strata 10 0.0 1.0 2 equilibrate 0 cycles 2 blocks 1 summary summary.json &
    meta {meta}
run 20
print "OVERALL $(f_flow[1]:%.17g) $(f_flow[2]:%.17g)"
"""
NON_ASCII = "caf\u00e9_\u03c3\u2009\U0001F600"  # no ASCII space: it would split the meta words
META = {
    "note": ("${note}", NON_ASCII),
    "nan": ("nan", "nan"),
    "infinite": ("1e400", "1e400"),
    "negative_zero": ("-0", 0),
    "whole": ("1.0", 1.0),
    "exponent": ("1E5", 1e5),
    "sum": ("0.30000000000000004", 0.1 + 0.2),
    "uint64": ("12345678901234567890", 12345678901234567890),
    "padded": ('" 7"', " 7"),
}


@pytest.mark.parametrize("engine", hosts.MODES)
def test_meta_values_and_non_finite_numbers(engine, tmp_path):
    meta = " ".join(f"{k} {text}" for k, (text, _) in META.items())
    deck = META_DECK.format(meta=meta)
    res = engines.run_lammps(
        deck,
        tmp_path,
        variables={"inputs": str(engines.INPUTS), "note": NON_ASCII},
        engine=engine,
    ).check()
    raw = (tmp_path / "summary.json").read_bytes()
    assert max(raw) < 0x80, "summary.json holds bytes beyond ASCII"
    summary = json.loads(raw)
    parameters = summary["parameters"]
    for key, (_, expected) in META.items():
        assert parameters[key] == expected and type(parameters[key]) is type(expected), (
            key,
            parameters[key],
        )
    assert "\\u00e9" in raw.decode() and "\\ud83d\\ude00" in raw.decode()  # UTF-16 pair
    [[v, err]] = printed(res.stdout, "OVERALL")
    assert summary["overall"]["v"] == v and v == pytest.approx(1 / 3, rel=1e-14)
    assert math.isnan(err) and summary["overall"]["err"] is None
    assert summary["overall"]["block_values"] == [v]

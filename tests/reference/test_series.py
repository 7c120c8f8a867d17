# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""series.npy, the per-cycle series: NumPy's format 1.0, '<f8', C order, one row per cycle from
step 0 (the equilibration included), the columns the summary names; the sums the blocks are made
of, so that every block of summary.json and strata.dat is its cycles' sum over their count."""

import numpy as np
import pytest

from tests.reference import kernel

PROTOCOL = dict(kernel.SMALL, cycles=12, equilibrate=2, blocks=5)  # blocks of 2 cycles


def strata_blocks(path):
    """strata.dat's records: per block, {level: (Ncount, vx)}."""
    blocks, rows = [], [l.split() for l in path.read_text().splitlines() if not l.startswith("#")]
    k = 0
    while k < len(rows):
        levels = int(rows[k][1])
        blocks.append(
            {int(r[0]) - 1: (float(r[2]), float(r[3])) for r in rows[k + 1 : k + 1 + levels]}
        )
        k += 1 + levels
    return blocks


def test_the_file_is_numpy_format_1_0_of_little_endian_doubles_in_c_order(tmp_path):
    kernel.run(tmp_path, **PROTOCOL).check_returncode()
    with open(tmp_path / "series.npy", "rb") as f:
        assert np.lib.format.read_magic(f) == (1, 0)
        shape, fortran_order, dtype = np.lib.format.read_array_header_1_0(f)
    nlevels = kernel.summary(tmp_path)["parameters"]["nlevels"]
    assert shape == (PROTOCOL["cycles"], 2 + 2 * nlevels + 1)
    assert fortran_order is False and dtype.str == "<f8"


@pytest.mark.parametrize("strata", ["yes", "no"])
def test_every_block_is_its_cycles_sum_over_their_count(tmp_path, strata):
    kernel.run(tmp_path, **PROTOCOL, strata=strata).check_returncode()
    s = kernel.summary(tmp_path)
    series = kernel.series(tmp_path)
    nlevels = s["parameters"]["nlevels"]
    columns = ["sum_vx", "count"]
    if strata == "yes":
        columns += [f"{q}_{l}" for l in range(nlevels) for q in ("sum_vx", "count")]
        columns += ["count_above"]
    assert s["series"] == {"file": "series.npy", "columns": columns, "cycles": PROTOCOL["cycles"]}
    assert series.shape == (PROTOCOL["cycles"], len(columns))
    col = {name: series[:, k] for k, name in enumerate(columns)}
    # every cycle counts each grain at each of its steps, equilibration included
    assert np.all(col["count"] == s["grains"] * kernel.STEPS_PER_CYCLE)

    cycles_per_block = s["block_cycles"]
    first = PROTOCOL["equilibrate"]
    blocks = [
        slice(first + b * cycles_per_block, first + (b + 1) * cycles_per_block)
        for b in range(PROTOCOL["blocks"])
    ]
    values = [col["sum_vx"][b].sum() / col["count"][b].sum() for b in blocks]
    assert values == pytest.approx(s["overall"]["block_values"], rel=1e-12, abs=1e-15)
    if strata == "no":
        return
    # the levels: all grain-steps in a level or above them, and each block's level flow and
    # mean occupation (Ncount = grain-steps / steps) as strata.dat has them
    levels = sum(col[f"count_{l}"] for l in range(nlevels)) + col["count_above"]
    assert np.all(levels == col["count"])
    steps = cycles_per_block * kernel.STEPS_PER_CYCLE
    for b, record in zip(blocks, strata_blocks(tmp_path / "strata.dat")):
        for level, (ncount, vx) in record.items():
            count = col[f"count_{level}"][b].sum()
            assert ncount == pytest.approx(count / steps, rel=1e-11)
            flow = col[f"sum_vx_{level}"][b].sum() / count if count else 0.0
            assert vx == pytest.approx(flow, rel=1e-10, abs=1e-12)

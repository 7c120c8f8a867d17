# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A state that is not a number is tagged non_finite, though it fails the overlap rule too: two
grains on one spot (r = 0) make their force 0/0, and they are closer than overlap_limit sigma."""

from tests.reference import kernel

DIAMETER_1_UNIT_MASS = 1.9098593171027443  # the density of a sphere of diameter 1 and mass 1

DATA = f"""two grains on one spot

2 atoms
2 atom types
0 10 xlo xhi
-1 20 ylo yhi
-0.5 0.5 zlo zhi

Atoms # sphere

1 1 1.0 {DIAMETER_1_UNIT_MASS} 5 5 0
2 1 1.0 {DIAMETER_1_UNIT_MASS} 5 5 0
"""


def test_grains_on_one_spot_are_non_finite_not_an_overlap(tmp_path):
    data = tmp_path / "spot.data"
    data.write_text(DATA)
    out = tmp_path / "run"
    res = kernel.run(out, from_data=data, cycles=1, equilibrate=0, blocks=1)
    assert res.returncode == 3
    (line,) = kernel.error_lines(res.stderr)
    assert line.startswith(
        "ERROR: [non_finite] sawtooth-ref: UNSTABLE, run aborted: step 0: grain 1 has a "
        "non-finite state"
    ), line
    s = kernel.summary(out)
    assert s["status"] == "stopped" and s["stop"]["tag"] == "non_finite"

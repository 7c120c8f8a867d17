# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Symmetry checks of the ratchet with independent expectations: mirroring the teeth reverses
the flow (x -> -x symmetry of the whole scene), and symmetric teeth or a flat base give no flow
within the block errors."""

import pytest

from analysis import engines

# s = 10, h = 4, f = 0.5 has a clear negative flow (about -0.05) in a few hundred cycles
BASE = dict(f=0.5, s=10, h=4, cycles=300, equilibrate=50, blocks=10, strata="no")


def flow(tmp_path, name, **change):
    run = engines.get("launcher").run_scene({**BASE, **change}, tmp_path / name)
    return run.check().summary().flow


def test_mirrored_teeth_reverse_the_flow(tmp_path):
    v, e = flow(tmp_path, "normal")
    vm, em = flow(tmp_path, "mirror", mirror="yes")
    combined = (e**2 + em**2) ** 0.5
    print(f"flow {v:+.4f} +- {e:.4f}, mirrored {vm:+.4f} +- {em:.4f}")
    assert abs(v) > 4 * e, "the reference point must have a significant flow"
    assert vm * v < 0 and abs(v + vm) < 3 * combined


@pytest.mark.parametrize("base", ["symmetric", "flat"])
def test_no_flow_without_asymmetry(tmp_path, base):
    v, e = flow(tmp_path, base, base=base)
    print(f"{base}: flow {v:+.4f} +- {e:.4f}")
    assert abs(v) < 3 * e + 1e-3

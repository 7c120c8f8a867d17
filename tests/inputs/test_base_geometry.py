# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The base as the deck builds it (type-2 atoms right after set-up, before any step), against the
sawtooth polyline of docs/model.md: disk counts from the edge lengths (round(length/0.165) intervals
per edge), every centre on the polyline, a disk at every valley and peak, equal spacing along
each edge with no gap, 99:1 projected edges; mirrored, symmetric and flat variants."""

import re

import numpy as np
import pytest

from analysis.lammps_files import read_dump
from tests.support import scene
from tests.support.scene import Profile

TOL = 1e-9


def base_after_setup(tmp_path, name, **variables):
    cwd = tmp_path / name
    res = scene.run_scene(
        cwd, scene.deck_text(scene.STATE_DUMP, stop=True), h=1, **variables
    ).check()
    state = read_dump(cwd / "state.dump")
    base = {k: v[state["type"] == 2] for k, v in state.items()}
    return res, base


def printed_base_count(res):
    m = re.search(r"base disks = (\d+)", res.stdout)
    assert m, "the deck no longer prints 'base disks = N'"
    return int(m.group(1))


def check_on_profile(base, prof):
    d = prof.distance(base["x"], base["y"])
    assert d.max() < TOL, f"a base disk centre is {d.max():.3g} off the polyline"


def check_spacing(base, prof):
    """Consecutive centres along the profile (periodic): equal intervals on each edge, none
    wider than a disk diameter (0.33), so the surface has no gap at all, let alone one a grain
    of diameter 0.9 could enter."""
    order = np.argsort(prof.arc(base["x"], base["y"]))
    x, y = base["x"][order], base["y"][order]
    dx = np.diff(np.r_[x, x[0] + prof.L])
    dx -= prof.L * np.round(dx / prof.L)
    gaps = np.hypot(dx, np.diff(np.r_[y, y[0]]))
    assert gaps.min() > 0.5 * prof.spacing, "two base disks (almost) coincide"
    assert gaps.max() < 0.33, f"gap of {gaps.max():.4f} between consecutive base disks"
    if prof.kind == "flat":
        assert np.allclose(gaps, prof.L / prof.n_gentle, rtol=0, atol=TOL)
        return
    allowed = np.array([prof.len_gentle / prof.n_gentle, prof.len_steep / prof.n_steep])
    off = np.abs(gaps[:, None] - allowed[None]).min(axis=1)
    assert off.max() < TOL, "spacing along an edge is not length/intervals"
    # per tooth: n_gentle intervals of the gentle length, n_steep of the steep one
    on_gentle = np.abs(gaps - allowed[0]) < TOL
    if abs(allowed[0] - allowed[1]) > TOL:
        assert on_gentle.sum() == prof.s * prof.n_gentle
        assert (~on_gentle).sum() == prof.s * prof.n_steep


def check_carries(base, points, what, L):
    for px, py in points:
        d = np.hypot(scene.periodic_dx(base["x"], px, L), base["y"] - py)
        assert d.min() < TOL, f"no base disk at the {what} ({px:.6g}, {py:.6g})"


@pytest.mark.parametrize("s", [1, 9, 10, 20, 40, 45])
def test_sawtooth_base(tmp_path, s):
    res, base = base_after_setup(tmp_path, f"s{s}", s=s)
    prof = Profile(90.0, s)
    n = len(base["x"])
    # independent counts from the edge lengths
    assert prof.per_tooth == prof.n_gentle + prof.n_steep
    assert n == prof.total == s * prof.per_tooth, f"{n} base disks, expected {prof.total}"
    assert printed_base_count(res) == n
    # per tooth (a disk at the valley x = k w belongs to tooth k)
    tooth = np.floor((base["x"] + TOL) / prof.w).astype(int) % s
    assert np.array_equal(np.bincount(tooth, minlength=s), np.full(s, prof.per_tooth))
    check_on_profile(base, prof)
    check_carries(base, prof.valleys(), "valley", prof.L)
    check_carries(base, prof.peaks(), "peak", prof.L)
    check_spacing(base, prof)
    # 99:1 projected edges: in each tooth the highest disk (the peak) is 0.99 w from its valley
    for k in range(s):
        sel = tooth == k
        peak_x = base["x"][sel][np.argmax(base["y"][sel])]
        assert abs(peak_x - k * prof.w - 0.99 * prof.w) < TOL
        assert abs(base["y"][sel].max() - 2.0) < TOL and abs(base["y"][sel].min()) < TOL
    # disks: diameter 0.33, at rest, in the box
    assert np.allclose(2 * base["radius"], 0.33, rtol=0, atol=1e-15)
    assert not np.any(base["vx"]) and not np.any(base["vy"]) and not np.any(base["omegaz"])
    assert base["x"].min() >= 0 and base["x"].max() < 90.0


def test_counts_for_the_paper_teeth_numbers():
    """The independent rule itself, for s = 20 (w = 4.5): gentle edge sqrt(4.455^2 + 4) = 4.8834
    -> 30 intervals, steep sqrt(0.045^2 + 4) = 2.0005 -> 12; 42 per tooth, 840 in all."""
    prof = Profile(90.0, 20)
    assert (prof.n_gentle, prof.n_steep, prof.total) == (30, 12, 840)


def test_mirror_gives_mirrored_profile(tmp_path):
    _, plain = base_after_setup(tmp_path, "plain", s=10)
    _, mirror = base_after_setup(tmp_path, "mirror", s=10, mirror="yes")
    assert len(mirror["x"]) == len(plain["x"])
    prof = Profile(90.0, 10, mirror=True)
    check_on_profile(mirror, prof)
    check_carries(mirror, prof.peaks(), "mirrored peak", prof.L)
    check_carries(mirror, prof.valleys(), "valley", prof.L)
    # the same set of points as x -> L - x of the plain base
    a = np.c_[np.round(np.mod(90.0 - plain["x"], 90.0), 7) % 90.0, np.round(plain["y"], 7)]
    b = np.c_[np.round(np.mod(mirror["x"], 90.0), 7) % 90.0, np.round(mirror["y"], 7)]
    a, b = a[np.lexsort(a.T[::-1])], b[np.lexsort(b.T[::-1])]
    assert np.abs(a - b).max() < 1e-6
    # the steep edge is now on the left: from each valley (x = L - k w) the profile rises over
    # 0.01 w towards +x
    for k in range(10):
        valley = (90.0 - k * 9.0) % 90.0
        peak = valley + 0.01 * 9.0
        d = np.hypot(scene.periodic_dx(mirror["x"], peak, 90.0), mirror["y"] - 2.0)
        assert d.min() < TOL
    check_spacing(mirror, prof)


def test_symmetric_base(tmp_path):
    _, base = base_after_setup(tmp_path, "sym", s=10, base="symmetric")
    prof = Profile(90.0, 10, kind="symmetric")
    assert prof.n_gentle == prof.n_steep
    assert len(base["x"]) == prof.total
    check_on_profile(base, prof)
    check_carries(base, prof.peaks(), "peak at mid tooth", prof.L)
    check_carries(base, prof.valleys(), "valley", prof.L)
    check_spacing(base, prof)
    # mirror symmetric about every valley
    mx = np.round(np.mod(-base["x"], 90.0), 7) % 90.0
    a = np.c_[mx, np.round(base["y"], 7)]
    b = np.c_[np.round(base["x"], 7) % 90.0, np.round(base["y"], 7)]
    a, b = a[np.lexsort(a.T[::-1])], b[np.lexsort(b.T[::-1])]
    assert np.abs(a - b).max() < 1e-6


@pytest.mark.parametrize("mirror", ["no", "yes"])
def test_flat_base(tmp_path, mirror):
    res, base = base_after_setup(tmp_path, "flat" + mirror, s=10, base="flat", mirror=mirror)
    prof = Profile(90.0, 10, kind="flat")
    n = len(base["x"])
    assert n == prof.total == round(90 / 0.165) == 545
    assert printed_base_count(res) == n
    assert np.abs(base["y"]).max() < TOL
    xs = np.sort(np.mod(base["x"], 90.0))
    assert np.allclose(xs, np.arange(n) * 90.0 / n, rtol=0, atol=TOL)
    check_spacing(base, prof)


def test_non_integer_width(tmp_path):
    """L = 30.5 with s = 10: w = 3.05, the base still closes periodically."""
    _, base = base_after_setup(tmp_path, "w305", s=10, width=30.5)
    prof = Profile(30.5, 10)
    assert len(base["x"]) == prof.total
    check_on_profile(base, prof)
    check_carries(base, prof.peaks(), "peak", prof.L)
    check_spacing(base, prof)

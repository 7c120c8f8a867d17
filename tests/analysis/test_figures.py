# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Every figure is one a referee can read: each committed picture of docs/figures/ and
docs/figures/full/ is redrawn from the CSV beside it and checked, as are the movie's frame and the
special points of each style. The checks, from the extents matplotlib's renderer gives: a map has
a colour bar with its unit and labelled contours; every numeric axis names its unit in
parentheses; no two tick labels of an axis overlap; no text leaves the canvas (a title cut off);
error bars say what they are; the snapshot and the movie carry an arrow-scale key. Each check is
shown to fail on a figure drawn the way it must not be."""

import math
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from PIL import Image  # noqa: E402

from analysis import error_vs_runtime, field_plot, figures, movie, parameters  # noqa: E402
from analysis import reproduce  # noqa: E402
from analysis.results import Summary  # noqa: E402

DOCS = Path(__file__).resolve().parents[2] / "docs" / "figures"
# drawn by bench/reference_vs_lammps.py, a benchmark's plot, not a figure of the harness
BENCHMARK_PLOTS = {"cost_per_grain_step.png"}
UNIT = re.compile(r"\(([^()]+)\)\s*$")


# ---------------------------------------------------------------------------------------------
# the checks


def renderer(fig):
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def texts(fig):
    """The texts a reader sees: visible, not empty, and of the tick labels only those of ticks
    within their axis's range (matplotlib keeps labels of ticks outside it, undrawn)."""
    r = renderer(fig)
    ticks = {id(t) for ax in fig.axes for t in ax.get_xticklabels() + ax.get_yticklabels()}
    drawn = {id(t) for ax in fig.axes for axis in "xy" for t in shown_tick_labels(ax, axis, r)}
    return [
        t
        for t in fig.findobj(Text)
        if t.get_visible() and t.get_text().strip() and (id(t) not in ticks or id(t) in drawn)
    ]


def outside_the_canvas(fig) -> list:
    """Texts that leave the figure (by more than a pixel): cut off in the picture."""
    r = renderer(fig)
    box = fig.bbox
    out = []
    for t in texts(fig):
        e = t.get_window_extent(r)
        if e.x0 < box.x0 - 1 or e.y0 < box.y0 - 1 or e.x1 > box.x1 + 1 or e.y1 > box.y1 + 1:
            out.append(t.get_text())
    return out


def shown_tick_labels(ax, axis, r):
    """The tick labels of an axis that are drawn: visible, not empty, of a tick within the
    axis's range."""
    which = ax.xaxis if axis == "x" else ax.yaxis
    low, high = sorted(which.get_view_interval())
    slack = 1e-9 * max(abs(low), abs(high), 1.0)
    return [
        t
        for t, at in zip(which.get_majorticklabels(), which.get_majorticklocs())
        if t.get_visible() and t.get_text().strip() and low - slack <= at <= high + slack
    ]


def overlapping_tick_labels(fig) -> list:
    """Pairs of tick labels of one axis whose extents overlap (by more than half a pixel)."""
    r = renderer(fig)
    pairs = []
    for ax in fig.axes:
        for axis in ("x", "y"):
            boxes = [(t.get_text(), t.get_window_extent(r)) for t in shown_tick_labels(ax, axis, r)]
            for i, (a, ea) in enumerate(boxes):
                for b, eb in boxes[i + 1 :]:
                    dx = min(ea.x1, eb.x1) - max(ea.x0, eb.x0)
                    dy = min(ea.y1, eb.y1) - max(ea.y0, eb.y0)
                    if dx > 0.5 and dy > 0.5:
                        pairs.append((a, b))
    return pairs


def numeric(text) -> bool:
    return re.sub(r"\\mathdefault|[${}\\^−+\-.,\s]", "", text).isdigit()


def axes_without_units(fig) -> list:
    """Axes whose tick labels are numbers and whose label names no unit in parentheses."""
    r = renderer(fig)
    missing = []
    for ax in fig.axes:
        for axis in ("x", "y"):
            labels = shown_tick_labels(ax, axis, r)
            if labels and all(numeric(t.get_text()) for t in labels):
                label = getattr(ax, f"get_{axis}label")()
                if not UNIT.search(label):
                    missing.append(f"{axis} axis {label!r} of {ax.get_title()!r}")
    return missing


def colour_bars(fig) -> list:
    return [ax for ax in fig.axes if hasattr(ax, "_colorbar")]


def contour_labels(ax) -> list:
    return [t for t in ax.texts if re.fullmatch(r"[+−-]?\d+\.\d+", t.get_text())]


def check_readable(fig, style=None):
    """Every check that applies to the figure's style."""
    assert outside_the_canvas(fig) == []
    assert overlapping_tick_labels(fig) == []
    assert axes_without_units(fig) == []
    said = " ".join(t.get_text() for t in texts(fig))
    if style == "contour":
        bars = colour_bars(fig)
        assert len(bars) == 1, "a map without its colour bar"
        assert UNIT.search(bars[0].get_ylabel() or bars[0].get_xlabel())
        assert contour_labels(fig.axes[0]), "contours without labels"
    if style in ("profiles", "gamma", "controls", "flow_curves", "gap", "gap_profiles"):
        assert "error bars: ±1 standard error of" in said
    if style in ("snapshot", "movie"):
        assert re.search(r"key: [\d.]+ σ/τ", said), "arrows without a scale key"


# ---------------------------------------------------------------------------------------------
# the checks can fail


def test_the_checks_see_overprinted_tick_labels_and_a_cut_title():
    fig, ax = plt.subplots(figsize=(5, 3.5))
    labels = ["sawtooth", "sawtooth mirrored", "symmetric", "symmetric mirrored", "flat"]
    ax.bar(labels, [1, 2, 3, 4, 5])
    ax.set_title("Controls: sawtooth, mirrored, symmetric and flat bases (s = 10, h = 4, f = 0.5)")
    fig.tight_layout()
    assert overlapping_tick_labels(fig)
    assert outside_the_canvas(fig)
    plt.close(fig)


def test_the_checks_see_a_map_without_colour_bar_and_an_axis_without_unit():
    fig, ax = plt.subplots()
    ax.contourf([0, 1], [0, 1], [[0, 1], [1, 2]])
    ax.set_xlabel("z")
    ax.set_ylabel("v (σ/τ)")
    assert colour_bars(fig) == [] and contour_labels(ax) == []
    assert axes_without_units(fig) == ["x axis 'z' of ''"]
    with pytest.raises(AssertionError):
        check_readable(fig, "contour")
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# the committed figures


def committed():
    return sorted(p for p in DOCS.rglob("*.png") if p.name not in BENCHMARK_PLOTS)


def redrawn(png: Path):
    """The figure of a committed picture, drawn again from the CSV(s) beside it, and its style."""
    if png.stem == "error_vs_runtime":
        return error_vs_runtime.plot(figures.read_table(png.with_suffix(".csv"))), "curves"
    if png.stem.startswith("field_"):  # drawn from a run's flow field by analysis/field_plot.py
        return field_plot.redraw(png)
    fig = reproduce.FIGURES[png.stem]
    table, grain_table = reproduce.csv_paths(fig, png.parent)
    rows = figures.read_table(table)
    grains = figures.read_table(grain_table) if grain_table else None
    return reproduce.picture(fig, rows, grains), fig.style


@pytest.mark.parametrize("png", committed(), ids=lambda p: str(p.relative_to(DOCS)))
def test_every_committed_figure_is_readable_and_drawn_from_its_csv(png):
    fig, style = redrawn(png)
    check_readable(fig, style)
    with Image.open(png) as picture:  # the picture is this drawing: the same size in pixels
        width, height = fig.get_size_inches() * figures.DPI
        assert picture.size == (round(width), round(height))
    plt.close(fig)


def test_every_committed_figure_has_its_numbers_beside_it():
    for png in committed():
        assert png.with_suffix(".csv").exists(), f"{png}: no CSV to redraw it from"
    assert (DOCS / "full" / "fig1_grains.csv").exists()


def test_every_csv_header_names_its_units():
    for table in DOCS.rglob("*.csv"):
        header = table.read_text().splitlines()[0].split(",")
        for column in header:
            name = column.split(" (")[0]
            if name in figures.UNITS:
                assert column == f"{name} ({figures.UNITS[name]})", (table, column)
            else:
                counts = {"blocks", "cycles", "replicas", "cycles_used"}
                assert name in figures.TEXT_COLUMNS | counts, (table, column)


# ---------------------------------------------------------------------------------------------
# special points, sparse maps, fake points


def point(f, s, flow, status="ok", **extra):
    return {
        "f": f,
        "s": s,
        "flow": flow,
        "err": 0.001,
        "blocks": 10,
        "status": status,
        "flag": "",
        "retry": "",
        **extra,
    }


def markers(ax, marker):
    return [
        (x, y)
        for line in ax.get_lines()
        if line.get_marker() == marker
        for x, y in zip(line.get_xdata(), line.get_ydata())
    ]


def test_a_map_marks_failed_flagged_retried_and_missing_points():
    rows = [point(f, s, 0.01 * f * s) for f in (0.3, 0.4, 0.5) for s in (5, 10, 20)]
    rows[0] = point(0.3, 5, None, status="failed")
    rows[1] = point(0.3, 10, None, status="pending")
    rows[4]["flag"] = "unconverged"
    rows[5]["retry"] = "stopped [step_limit] at dt = 0.005; run again at dt = 0.0025"
    fig = figures.contour_figure(rows, "f", "s", "test map")
    check_readable(fig, "contour")
    ax = fig.axes[0]
    assert markers(ax, "X") == [(0.3, 5.0)] and markers(ax, "+") == [(0.3, 10.0)]
    flagged = [
        l for l in ax.get_lines() if l.get_marker() == "o" and l.get_markerfacecolor() == "none"
    ]
    assert [(l.get_xdata()[0], l.get_ydata()[0]) for l in flagged] == [(0.4, 10.0)]
    assert markers(ax, "^") == [(0.4, 20.0)]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == [
        "failed (results.csv: error)",
        "not run",
        "flagged: error doubtful (CSV column flag)",
        "run at a smaller dt (column retry)",
    ]
    plt.close(fig)


@pytest.mark.parametrize("n", [0, 1, 3])
def test_a_map_with_too_few_points_says_so(n):
    rows = [
        point(0.5, s, 0.02 if k < n else None, "ok" if k < n else "failed")
        for k, s in enumerate((5, 10, 20))
    ]
    fig = figures.contour_figure(rows, "f", "s", "sparse")
    said = " ".join(t.get_text() for t in fig.axes[0].texts)
    assert f"too few points with a flow for contours: {n}" in said
    assert colour_bars(fig) == [] and outside_the_canvas(fig) == []
    plt.close(fig)


def test_curves_and_bars_mark_failed_and_flagged_points():
    rows = [dict(point(f, 10, -0.01 * f), Gamma=f * 8) for f in (0.4, 0.5, 0.6)]
    rows[1] = dict(point(0.5, 10, None, status="failed"), Gamma=4.0)
    rows[2]["flag"] = "unconverged"
    fig = figures.flow_vs_gamma_figure(rows, "gamma")
    check_readable(fig, "gamma")
    assert markers(fig.axes[0], "X") == [(4.0, 0.0)]
    plt.close(fig)
    bars = [
        dict(point(0.5, 10, -0.05), label="sawtooth"),
        dict(point(0.5, 10, None, status="failed"), label="sawtooth mirrored"),
        dict(point(0.5, 10, 0.01, flag="unconverged"), label="flat"),
    ]
    fig = figures.controls_figure(bars, "controls")
    check_readable(fig, "controls")
    ax = fig.axes[0]
    assert "failed" in " ".join(t.get_text() for t in ax.texts)
    assert [p.get_facecolor()[3] for p in ax.patches if p.get_width() == 0.01] == [0.0]  # open
    plt.close(fig)
    levels = [
        dict(point(0.5, s, None), z=z, v=0.1 - 0.01 * z, count=5.0)
        for s in (10, 20)
        for z in (0.6, 1.8)
    ]
    levels.append(point(0.5, 40, None, status="failed"))
    fig = figures.profiles_figure(levels, "profiles")
    check_readable(fig, "profiles")
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert legend == ["s = 10", "s = 20", "s = 40: failed, no profile"]
    plt.close(fig)


@pytest.mark.parametrize(
    "kind, replicas, said",
    [
        ("replicas", 4, "error bars: ±1 standard error of 4 replicas combined"),
        ("one run", 1, "of one run (unchecked by replicas: a lower bound"),
        ("blocks of one run", 1, "of the 10 block means of one run"),
        ("", None, "of the 10 block means of one run"),  # a table from before the column
    ],
)
def test_a_caption_says_what_its_error_bars_are(kind, replicas, said):
    rows = [
        dict(point(0.5, 10, -0.05), Gamma=4.0, blocks=10, error_from=kind, replicas=replicas),
        dict(point(0.6, 10, -0.06), Gamma=5.0, blocks=10, error_from=kind, replicas=replicas),
    ]
    fig = figures.flow_vs_gamma_figure(rows, "gamma")
    assert said in fig.axes[0].get_title()
    plt.close(fig)
    mixed = [dict(rows[0], error_from="replicas"), dict(rows[1], error_from="one run")]
    assert "the kind each point's error_from says" in figures.error_note(mixed)


def test_error_vs_runtime_draws_both_curves_and_the_target_rules_star():
    def row(estimate, c, err, replicas=4):
        return dict(
            engine="reference",
            point="demo",
            f=0.5,
            s=10,
            h=4,
            dt=0.005,
            estimate=estimate,
            replicas=replicas,
            cycles=c,
            cpu_time=c / 100,
            flow=-0.04,
            err=err,
            converged="True",
            status="ok",
            message="",
        )

    rows = [row("replicas", c, 1 / math.sqrt(c)) for c in (1000, 10000, 100000)]
    rows += [row("one run", c, 0.3 / math.sqrt(c), 1) for c in (300, 3000, 30000)]
    rows += [row("target rule", 12000, 0.0029), row("replicas", 99, 1.0) | {"status": "error"}]
    fig = error_vs_runtime.plot(rows, target=0.003)
    check_readable(fig)
    lines = fig.axes[0].get_lines()
    solid = [list(l.get_ydata()) for l in lines if l.get_linestyle() == "-"]
    dashed = [
        list(l.get_ydata()) for l in lines if l.get_linestyle() == "--" and len(l.get_xdata()) > 2
    ]
    stars = [l for l in lines if l.get_marker() == "*"]
    assert solid == [[1 / math.sqrt(c) for c in (1000, 10000, 100000)]]  # the failed row left out
    assert dashed == [[0.3 / math.sqrt(c) for c in (300, 3000, 30000)]]
    assert len(stars) == 1 and list(stars[0].get_xdata()) == [12000]
    plt.close(fig)


def test_the_movie_frame_has_axes_a_level_key_and_an_arrow_key():
    values = parameters.defaults()
    n = 400  # steps per cycle
    xs, ys = np.meshgrid(np.arange(0.5, 20), np.arange(3.0, 7.0))
    frame = {
        "step": 100,
        "id": np.arange(1, xs.size + 1, dtype=float),
        "type": np.ones(xs.size),
        "x": xs.ravel(),
        "y": ys.ravel(),
        "radius": np.full(xs.size, 0.45),
    }
    levels = [{int(i): int(y // 1.2) for i, y in zip(frame["id"], frame["y"])}]
    summary = Summary(
        {
            "steps_per_cycle": n,
            "parameters": {**values, "width": 20.0, "s": 10},
            "levels": [
                dict(
                    level=l,
                    z=1.2 * l + 0.6,
                    v=0.05 * (2 - l),
                    err=0.01,
                    count=5.0,
                    density=0.5,
                    blocks_used=10,
                )
                for l in range(5)
            ],
        }
    )
    fig, draw = movie.frame_figure([frame], levels, summary, (0.0, 20.0))
    draw(0)
    check_readable(fig, "movie")
    (bar,) = colour_bars(fig)
    assert UNIT.search(bar.get_xlabel()) and "level" in bar.get_xlabel()
    plt.close(fig)

# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The suite's outputs: per case a CSV of its runs and a plot of error against dt; for the suite
summary.csv, summary.json and summary.txt (the table printed at the end)."""

import csv
import json
import math
from dataclasses import asdict
from pathlib import Path

import numpy as np

from analysis.stability import families
from analysis.stability.search import SAFETY

CSV_FIELDS = (
    "case",
    "dt",
    "dt_used",
    "status",
    "exit_code",
    "stop_reason",
    "message",
    "error",
    "error2",
    "wall_time",
    "summary_claims_success",
    "role",
)
MEASURE = {name: f.measure for name, f in families.FAMILIES.items()}


def write_case_csv(result, path):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_FIELDS)
        for p in result.points + ([result.baseline_point] if result.baseline_point else []):
            w.writerow(
                [
                    p.case,
                    f"{p.dt:.8g}",
                    f"{p.dt_used:.10g}",
                    p.status,
                    p.exit_code,
                    p.stop_reason,
                    p.message,
                    f"{p.error:.6e}",
                    f"{p.error2:.6e}",
                    f"{p.wall_time:.3f}",
                    int(p.summary_claims_success),
                    p.role,
                ]
            )


# predicted limits drawn on a case's plot, when within its dt range
PLOTTED_PREDICTIONS = (
    ("two_body", "C1"),
    ("two_body_pair", "C1"),
    ("network_initial", "C4"),
    ("network", "C5"),
)
PLOT_DT_MAX = 0.1


def plot_case(result, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = result.case
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    ok = [p for p in result.points if p.stable and np.isfinite(p.error) and p.error > 0]
    bad = [p for p in result.points if not p.stable]
    if ok:
        ax.loglog(
            [p.dt_used for p in ok], [p.error for p in ok], "o-", color="C0", ms=4, label="stable"
        )
        ref = [p for p in ok if p.role == "bisection"]
        if ref:
            ax.loglog(
                [p.dt_used for p in ref],
                [p.error for p in ref],
                "s",
                color="C0",
                ms=6,
                mfc="none",
                label="bisection",
            )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ytop = max([p.error for p in ok] + [result.tolerance]) * 3.0
    ybot = min([p.error for p in ok] + [result.tolerance]) / 3.0
    stopped = [p for p in bad if p.status == "unstable"]
    garbage = [p for p in bad if p.status in ("diverged", "crashed")]
    other = [p for p in bad if p.status in ("error", "timeout")]
    for pts, mark, colour, label in (
        (stopped, "x", "C3", "stopped by the engine"),
        (garbage, "^", "C1", "not stopped: garbage / crash"),
        (other, "s", "0.5", "failed otherwise"),
    ):
        if pts:
            ax.plot(
                [p.dt_used for p in pts],
                [ytop] * len(pts),
                mark,
                color=colour,
                ms=8,
                mew=2,
                mfc="none" if mark != "x" else colour,
                label=label,
            )
    ax.axhline(result.tolerance, color="k", ls=":", lw=1, label=f"tolerance {result.tolerance:g}")
    if math.isfinite(result.dt_stable):
        ax.axvline(
            result.dt_stable,
            color="C2",
            ls="--",
            lw=1,
            label=f"largest stable {result.dt_stable:.3g}",
        )
    for key, style in PLOTTED_PREDICTIONS:
        v = result.predictions.get(key)
        if v and math.isfinite(v) and v < PLOT_DT_MAX:
            ax.axvline(v, color=style, ls="-.", lw=1, label=f"{key} bound {v:.3g}")
    ax.set_ylim(ybot, ytop * 2.0)
    ax.set_xlabel("dt used (tau)")
    ax.set_ylabel("error")
    ax.set_title(f"{c.name}: {c.description}", fontsize=8)
    ax.text(0.02, 0.02, result.family.measure, transform=ax.transAxes, fontsize=6)
    ax.legend(fontsize=6, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def fmt(x, spec=".3g"):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def summary_rows(results):
    rows = []
    for r in results:
        ends = sorted({p.stop_reason for p in r.points if not p.stable and p.stop_reason})
        stable = fmt(r.dt_stable)
        if math.isfinite(r.dt_stable) and not math.isfinite(r.dt_unstable):
            stable = f">={stable}"
        if not math.isfinite(r.dt_stable) and r.points:
            stable = f"<{fmt(min(p.dt_used for p in r.points))}"
        e005 = fmt(r.error_at_0005) if r.status_at_0005 == "ok" else (r.status_at_0005 or "-")
        pred = r.predictions
        if "two_body" in pred:
            p = f"2body {fmt(pred['two_body_at_contact'])}-{fmt(pred['two_body'])}"
        elif "network" in pred:
            p = (
                f"net {fmt(pred['network_initial'])}/{fmt(pred['network'])} "
                f"pair {fmt(pred['two_body_pair'])}"
            )
        else:
            p = ""
        rows.append(
            dict(
                case=r.case.name,
                kind=r.case.family,  # the column's name in summary.csv
                largest_stable_dt=stable,
                first_unstable_dt=fmt(r.dt_unstable),
                error_at_0005=e005,
                tolerance=f"{r.tolerance:g}",
                safe_dt=fmt(r.safe_dt),
                order=fmt(r.order, ".2f"),
                prediction=p,
                unstable_ended_by=",".join(ends),
                false_success=sum(1 for q in r.points if not q.stable and q.summary_claims_success),
            )
        )
    return rows


def summary_table(results):
    rows = summary_rows(results)
    cols = [
        ("case", 11),
        ("largest_stable_dt", 9),
        ("first_unstable_dt", 9),
        ("error_at_0005", 10),
        ("tolerance", 6),
        ("safe_dt", 8),
        ("order", 5),
        ("unstable_ended_by", 15),
        ("prediction", 30),
    ]
    head = {
        "case": "case",
        "largest_stable_dt": "stable<=",
        "first_unstable_dt": "unstable",
        "error_at_0005": "err@0.005",
        "tolerance": "tol",
        "safe_dt": "safe dt",
        "order": "order",
        "unstable_ended_by": "ended by",
        "prediction": "predicted limit",
    }
    lines = [" ".join(f"{head[k]:<{w}s}" for k, w in cols)]
    for row in rows:
        lines.append(" ".join(f"{str(row[k]):<{w}s}" for k, w in cols))
    lines.append("measures: " + "; ".join(f"{k}: {v}" for k, v in MEASURE.items()))
    lines.append(
        f"safe dt: largest tested dt with error <= tol, every smaller dt stable, and "
        f"<= {SAFETY} x largest stable dt. order: log-log slope of the error there."
    )
    lines.append(
        "predicted limit: 2body = two-body damping bound with the stiffness at contact"
        " - 2 m_eff/gamma_n; net = contact-network linear bound at t = 0 / smallest"
        " over the run; pair = 2 x 0.45/gamma_n"
    )
    for r in rows:
        if r["false_success"]:
            lines.append(
                f"ENGINE DEFECT: {r['case']}: {r['false_success']} stopped run(s) left "
                f"a summary.json claiming success"
            )
    for r in results:
        for p in r.points:
            if p.status == "diverged":
                lines.append(f"NOT STOPPED: {r.case.name} dt {p.dt_used:.4g}: {p.message}")
            elif p.status == "crashed":
                lines.append(
                    f"CRASHED: {r.case.name} dt {p.dt_used:.4g}: {p.message} (in {p.run_dir})"
                )
    return "\n".join(lines)


def write_outputs(results, out, engine, settings, wall):
    out = Path(out)
    for r in results:
        write_case_csv(r, out / r.case.name / f"{r.case.name}.csv")
        plot_case(r, out / r.case.name / f"{r.case.name}.png")
    rows = summary_rows(results)
    with open(out / "summary.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    js = dict(engine=engine, settings=asdict(settings), wall_time=wall, cases=[])
    for r in results:
        js["cases"].append(
            dict(
                name=r.case.name,
                kind=r.case.family,  # the key's name in summary.json
                description=r.case.description,
                params=r.case.params,
                measure=r.family.measure,
                tolerance=r.tolerance,
                dt_stable=_num(r.dt_stable),
                dt_unstable=_num(r.dt_unstable),
                error_at_0005=_num(r.error_at_0005),
                safe_dt=_num(r.safe_dt),
                order=_num(r.order),
                predictions={k: _num(v) for k, v in r.predictions.items()},
                reference=asdict(r.baseline_point) if r.baseline_point else {},
                notes=r.notes,
                points=[{k: _num(v) for k, v in asdict(p).items()} for p in r.points],
            )
        )
    (out / "summary.json").write_text(json.dumps(js, indent=1))
    (out / "summary.txt").write_text(summary_table(results) + "\n")


def _num(x):
    """JSON has no NaN or infinity: null."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x

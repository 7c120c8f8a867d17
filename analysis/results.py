# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The result of one scene run: the summary.json that fix flow/strata and the reference kernel
both write, read here and nowhere else."""

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

FILE = "summary.json"
PROTOCOL_KEYS = ("steps_per_cycle", "dt_used", "cycles", "equilibrate", "blocks", "block_cycles")
# what differs between two runs of the same physics: the run's identity, its process and how
# fast it ran
RUN_SPECIFIC = ("run_id", "process", "wall_time", "steps_per_second", "grain_steps_per_second")


def estimate(err):
    """A block error as a number: nan where the summary has none (null: fewer than two blocks
    held a value, so there is nothing to estimate it from)."""
    return math.nan if err is None else err


@dataclass(frozen=True)
class Level:
    """One height level of the stratified-flow measurement (docs/model.md): its index and centre z,
    the mean flow v with its block error, the mean grain count and areal density, and the number
    of blocks in which it held grains."""

    level: int
    z: float
    v: float
    err: float
    count: float
    density: float
    blocks_used: int


@dataclass
class Summary:
    """summary.json of one run (data: the file's content). A key a partial summary lacks raises
    KeyError naming it."""

    data: dict
    path: Path = None

    @classmethod
    def load(cls, path) -> "Summary":
        """The summary in a file, or in a run directory's summary.json; ValueError naming the file
        when it is missing or is no JSON object."""
        path = Path(path)
        if path.is_dir():
            path = path / FILE
        try:
            data = json.loads(path.read_text())
        except (OSError, ValueError) as e:
            raise ValueError(f"{path}: no readable summary ({e})") from e
        if not isinstance(data, dict):
            raise ValueError(f"{path}: not a summary (a JSON {type(data).__name__})")
        return cls(data, path)

    # how the run ended
    @property
    def finished(self) -> bool:
        """Did the run complete every block? ('finished' where the engine writes it.)"""
        if "finished" in self.data:
            return bool(self.data["finished"])
        return self.data.get("blocks_done") is not None and self.data.get(
            "blocks_done"
        ) == self.data.get("blocks")

    @property
    def status(self) -> str:
        return self.data.get("status", "finished" if self.finished else "unknown")

    @property
    def stop(self):
        """{"tag", "message"} of a stopped run, else None."""
        return self.data.get("stop")

    @property
    def ended_by(self):
        """What ended a finished run: "cycles" (all its blocks), "control" (its control file said
        stop at a block end), "steps" (the kernel's --steps); None for a run not finished (or a
        summary that predates the key)."""
        return self.data.get("ended_by")

    @property
    def cycles_done(self):
        """Base cycles run from step 0 (the rows of the series); None where the summary lacks
        it."""
        done = self.data.get("cycles_done")
        return None if done is None else int(done)

    @property
    def process(self) -> dict:
        """host, pid, started and updated (UTC ISO 8601) of the process that writes the run: with
        the status, what tells a live run from a dead one."""
        return dict(self.data.get("process") or {})

    def series(self):
        """The per-cycle series (series.npy beside the summary) as {column: array over cycles};
        None when the summary names no series. Row k is cycle k from step 0, equilibration
        included; a block's value is sum(sum_vx)/sum(count) over its cycles."""
        named = self.data.get("series")
        if not named:
            return None
        f = Path(named["file"])
        if not f.is_absolute() and self.path is not None:
            f = Path(self.path).parent / f
        try:
            table = np.load(f, allow_pickle=False)
        except (OSError, ValueError) as e:
            raise ValueError(f"{f}: no readable series ({e})") from e
        columns = list(named["columns"])
        if table.ndim != 2 or table.shape[1] != len(columns):
            raise ValueError(f"{f}: shape {table.shape}, not (cycles, {len(columns)} columns)")
        return {c: table[:, k] for k, c in enumerate(columns)}

    def incomplete_reason(self):
        """Why this summary is not a complete result (None when it is): a block not done, an
        overall flow that is no finite number, or a key missing."""
        try:
            if not self.finished:
                return f"{FILE}: {self.blocks_done} of {self.blocks} blocks done"
            v = self.flow[0]
        except (KeyError, TypeError, ValueError) as e:
            return f"{FILE} lacks {e}"
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            return f"{FILE}: flow is {v!r}"
        return None

    @property
    def blocks_done(self) -> int:
        return int(self.data["blocks_done"])

    @property
    def blocks(self) -> int:
        return int(self.data["blocks"])

    @property
    def levels_used(self):
        return self.data.get("levels_used")

    # what it measured
    @property
    def flow(self):
        """The overall flow and its block error, (v, err); err is nan with fewer than two blocks
        (no estimate: the engines write null)."""
        overall = self.data["overall"]
        return overall["v"], estimate(overall["err"])

    @property
    def block_values(self) -> list:
        """The overall flow of every finished block, in order."""
        return list(self.data["overall"]["block_values"])

    def levels(self, min_count=0.0) -> list:
        """Levels that held grains (in some block) with a mean count above min_count."""
        return [lev for lev in self._all_levels() if lev.blocks_used > 0 and lev.count > min_count]

    def _all_levels(self):
        return [
            Level(
                int(l["level"]),
                l["z"],
                l["v"],
                estimate(l["err"]),
                l["count"],
                l["density"],
                int(l["blocks_used"]),
            )
            for l in self.data["levels"]
        ]

    # what ran
    @property
    def protocol(self) -> dict:
        """f, dt (requested), dt_used, steps_per_cycle, cycles, equilibrate, blocks and
        block_cycles of the run."""
        p = self.parameters
        return {"f": p.get("f"), "dt": p.get("dt"), **{k: self.data.get(k) for k in PROTOCOL_KEYS}}

    @property
    def parameters(self) -> dict:
        return dict(self.data.get("parameters") or {})

    @property
    def provenance(self) -> dict:
        return dict(self.data.get("provenance") or {})

    @property
    def engine(self) -> str:
        return self.data.get("engine")

    @property
    def run_id(self) -> str:
        return self.data.get("run_id")

    @property
    def grains(self) -> int:
        return int(self.data["grains"])

    @property
    def steps_done(self) -> int:
        """Steps integrated by this run: as the engine counts them, else from its step counter,
        else (a finished run) cycles x steps_per_cycle."""
        if self.data.get("steps_done") is not None:
            return int(self.data["steps_done"])
        if self.data.get("step") is not None and self.data.get("first_step") is not None:
            return int(self.data["step"]) - int(self.data["first_step"])
        return int(self.data["steps_per_cycle"]) * int(self.data["cycles"])

    @property
    def grain_steps(self) -> int:
        return self.grains * self.steps_done

    @property
    def cost_per_grain_step(self):
        """The engine's wall time per grain-step (wall_time / (grains x steps_done)); None when
        the summary has no wall_time."""
        wall = self.data.get("wall_time")
        if wall is None or not self.grain_steps:
            return None
        return float(wall) / self.grain_steps

    def physics(self) -> dict:
        """The summary without what differs between two runs of the same physics (RUN_SPECIFIC,
        and the output directory among the parameters): two runs of one point compare equal."""
        d = {k: v for k, v in self.data.items() if k not in RUN_SPECIFIC}
        d["parameters"] = {k: v for k, v in self.parameters.items() if k != "out"}
        return d

    def table(self) -> str:
        rows = [f"{'level':>5s} {'z':>6s} {'grains':>8s} {'density':>8s} {'v':>10s} {'error':>9s}"]
        unmeasured = False
        for l in self._all_levels():
            if l.blocks_used == 0:
                continue
            known = math.isfinite(l.err)
            unmeasured |= not known
            err = f"{l.err:9.5f}" if known else "-".rjust(9)
            rows.append(
                f"{l.level:5d} {l.z:6.2f} {l.count:8.2f} {l.density:8.4f} {l.v:+10.5f} {err}"
            )
        if unmeasured:
            rows.append("(-: the level held grains in fewer than two blocks: no error estimate)")
        v, e = self.flow
        rows.append(
            f"overall flow v = {v:+.5f} +- {e:.5f}  ({self.data['blocks_done']} blocks, "
            f"{self.data['grains']} grains)"
        )
        return "\n".join(rows)

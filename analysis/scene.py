# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""One run of the sawtooth scene on a chosen engine, and its results (summary.json)."""

import json
import time
from dataclasses import dataclass
from pathlib import Path

from analysis import engines

DECK = engines.REPO / "inputs" / "in.sawtooth"

# The start of a deck built from the scene's pieces (inputs/*.lmp): styles, settings, parameters.
DECK_HEAD = (f"variable inputs index {DECK.parent}\n"
             "include ${inputs}/setup.lmp\ninclude ${inputs}/parameters.lmp\n")


@dataclass
class Summary:
    """The JSON summary written by fix flow/strata (or the reference kernel)."""
    data: dict

    @classmethod
    def load(cls, path) -> "Summary":
        return cls(json.loads(Path(path).read_text()))

    @property
    def flow(self):
        return self.data["overall"]["v"], self.data["overall"]["err"]

    def levels(self, min_count=0.0):
        """Levels with grains: list of (z, v, err, count, density)."""
        return [(l["z"], l["v"], l["err"], l["count"], l["density"]) for l in self.data["levels"]
                if l["blocks_used"] > 0 and l["count"] > min_count]

    def table(self) -> str:
        rows = [f"{'level':>5s} {'z':>6s} {'grains':>8s} {'density':>8s} {'v':>10s} {'error':>9s}"]
        for l in self.data["levels"]:
            if l["blocks_used"] == 0:
                continue
            rows.append(f"{l['level']:5d} {l['z']:6.2f} {l['count']:8.2f} {l['density']:8.4f} "
                        f"{l['v']:+10.5f} {l['err']:9.5f}")
        v, e = self.flow
        rows.append(f"overall flow v = {v:+.5f} +- {e:.5f}  ({self.data['blocks_done']} blocks, "
                    f"{self.data['grains']} grains)")
        return "\n".join(rows)


def run_scene(params: dict, out, engine="launcher", np=1, timeout=24 * 3600, extra=None):
    """Runs the scene with the given deck variables into directory out: inputs/in.sawtooth on a
    LAMMPS engine (launcher, plugin), or the reference kernel with the same names as options."""
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    start = time.time()
    if engine == "reference":
        if np != 1:
            raise ValueError("the reference kernel runs on one core (np = 1)")
        res = engines.run_reference({**params, **(extra or {})}, out, timeout=timeout)
    else:
        variables = {"inputs": str(DECK.parent), "out": str(out), **params, **(extra or {})}
        res = engines.run_lammps(DECK, out, variables=variables, mode=engine, np=np,
                                 timeout=timeout)
    res.wall_time = time.time() - start
    return res

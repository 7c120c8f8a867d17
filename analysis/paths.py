# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Where the harness's own files are: the repository (or PREFIX/share/sawtooth of an install, where
analysis/ and inputs/ are installed side by side) and its decks."""

from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
INPUTS = REPO / "inputs"
SCENE_DECK = INPUTS / "in.sawtooth"


def caller_path(text: str) -> Path:
    """argparse type= of every command's --out: a path relative to the caller's current directory,
    made absolute once at the command line, so that no later step (an engine started in another
    directory, a figure drawn after a sweep) reads it relative to anything else."""
    return Path(text).expanduser().resolve()

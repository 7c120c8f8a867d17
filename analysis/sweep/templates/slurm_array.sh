#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Slurm array job of a sawtooth sweep, written by `python3 -m analysis sweep ... --slurm`.
# Array task K runs the points of batch K in batches.json (next to this script) one after
# another, longest first, each with its own directory, marker, timeout and failure record: a
# failing point does not stop its batch-mates. Status, results and resubmission: the same sweep
# command with --status, --collect, --resubmit.
#SBATCH --job-name=@NAME@
#SBATCH --array=@ARRAY@
#SBATCH --ntasks=@NTASKS@
#SBATCH --cpus-per-task=1
#SBATCH --time=@TIME@
#SBATCH --output=@LOGS@/task-%a.out
#SBATCH --open-mode=append
@SBATCH@
@SETUP@
@ENVIRONMENT@
cd @REPO@ && exec @PYTHON@ -m analysis.sweep.slurm run @JOBDIR@ "$SLURM_ARRAY_TASK_ID"

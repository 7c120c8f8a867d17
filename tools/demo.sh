#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# The front door: set up everything (idempotent), then run the demo scene (h = 4, s = 10,
# f = 0.5, the paper's 1000 cycles) and show its stratified flow. Extra arguments go to
# 'python3 -m analysis demo' (e.g. --cycles 200 --equilibrate 20).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$repo/tools/setup.sh"
cd "$repo"
exec /usr/bin/python3 -m analysis demo "$@"

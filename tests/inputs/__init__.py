# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Tests of the scene decks (inputs/): what they build, check, run and write, on every engine
where the kernel has a twin option."""

# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Tests of the sawtooth scene decks (inputs/) and of fix flow/strata as the deck uses it."""

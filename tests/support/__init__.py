# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""The helpers the test rooms share (decks, hosts, packings, golden pairs and runs, the scene
runner and its independent models); they import the product and one another, never a test room."""

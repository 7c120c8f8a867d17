# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# The sawtooth version, read by the full build and by the plugin-only build (plugin/).
set(SAWTOOTH_VERSION 0.1.0)

# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""Command line of the sawtooth harness: python3 -m analysis COMMAND ... (see --help).
Each command lives in its own module with add_parser(subparsers) and run(args)."""

import argparse
import os
import sys

from analysis import compare, demo, error_vs_runtime, movie, point, reproduce, stability
from analysis.sweep import cli as sweep

COMMANDS = [demo, point, sweep, reproduce, compare, stability, error_vs_runtime, movie]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis", description=__doc__)
    ap.add_argument(
        "--prefix", help="take the engines from this install prefix (as SAWTOOTH_PREFIX)"
    )
    sub = ap.add_subparsers(dest="command", required=True)
    for module in COMMANDS:
        module.add_parser(sub)
    args = ap.parse_args(argv)
    if args.prefix:  # through the environment, so that worker processes see it too
        os.environ["SAWTOOTH_PREFIX"] = args.prefix
        os.environ.pop("SAWTOOTH_BUILD", None)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())

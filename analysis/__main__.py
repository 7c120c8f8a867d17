"""Command line of the sawtooth harness: python3 -m analysis COMMAND ... (see --help).
Each command lives in its own module with add_parser(subparsers) and run(args)."""

import argparse
import sys

from analysis import demo, error_vs_runtime, movie, reproduce, stability, sweep

COMMANDS = [demo, sweep, reproduce, stability, error_vs_runtime, movie]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    for module in COMMANDS:
        module.add_parser(sub)
    args = ap.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())

"""`python3 -m duet_analysis.plot [--out OUT] -- DIR`: the figures of a trial, sweep or protocol
folder (docs/figures.md) as OUT/NAME.png and NAME.pdf, each with the script NAME.py that redraws
it; OUT defaults to DIR. Prints every path written, one a line. Bad input: one line on standard
error, exit 2, nothing written."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Optional, Sequence

from .load import AnalysisInputError


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m duet_analysis.plot", description=__doc__.split("\n")[0])
    ap.add_argument("dir", metavar="DIR", help="a duet trial, sweep or protocol folder")
    ap.add_argument("--out", help="where to write (default: DIR)")
    ap.add_argument("--data-relative", metavar="PATH",
                    help="DIR as the kept scripts name it, relative to their final folder (default: DIR "
                         "relative to OUT; `duet plot --out` passes it, OUT being a temporary folder)")
    a = ap.parse_args(argv)
    from .plots import plot_folder  # after argparse: `--help` needs no matplotlib
    try:
        paths = plot_folder(a.dir, a.out, a.data_relative)
    except AnalysisInputError as e:
        print(f"duet_analysis.plot: {e}", file=sys.stderr)
        return 2
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())

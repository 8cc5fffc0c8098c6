"""Two timing stages of the same render folders, side by side: per timed folder, the second
stage's time ratio over the first's and each ratio's relative standard error.

A tool, not a study: it checks issue 26's repeatable clocks, that two runs of the
pipeline's timing stage on the same render folders agree (each time ratio within 5 % of
the other's). It came with the timing rounds to a target (63ef346); no run of it is
recorded in a commit message or doc.

The two stages are the `timing` jobs of two pipeline runs on the same folders, e.g. a
default run and the same workdir's timing jobs run again::

    cp -al results/default/timing /tmp/first
    .venv/bin/snakemake results/default/timing/statue/... --forcerun timing --cores 2 --config budget=default
    .venv/bin/python benchmarks/timing_compare.py /tmp/first results/default/timing [--json out.json]

Every JSON file (`localbalance time`'s report) under the first folder is matched by its path
under the second; a report that is the same in both (a unit that was not run again, e.g.
a hard-linked copy) is left out. It prints one line per folder and the largest |second/first − 1| and
relative SE (issue 26: within 5 %, each SE at most 3 %).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from localbalance.vocabulary import Timed


def compare(first: Path, second: Path) -> list[dict]:
    """Per folder of every report under ``first`` that ``second`` also has: its unit, the
    two ratios, their relative SEs, the second's ratio over the first's, the rounds run."""
    rows = []
    for path in sorted(first.rglob("*.json")):
        other = second / path.relative_to(first)
        if not other.is_file():
            continue
        if path.read_bytes() == other.read_bytes():
            continue   # not timed again
        a, b = (json.loads(p.read_text()) for p in (path, other))
        for folder, x in a[Timed.FOLDERS].items():
            y = b[Timed.FOLDERS][folder]
            if folder == a[Timed.REFERENCE]:
                continue   # 1 by definition
            rows.append({"unit": str(path.relative_to(first)), "folder": folder,
                         "ratio": [x[Timed.RATIO], y[Timed.RATIO]],
                         "relative_se": [x[Timed.RATIO_SE] / x[Timed.RATIO], y[Timed.RATIO_SE] / y[Timed.RATIO]],
                         "second_over_first": y[Timed.RATIO] / x[Timed.RATIO],
                         "rounds": [a[Timed.ROUNDS], b[Timed.ROUNDS]]})
    return rows


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("first", type=Path)
    p.add_argument("second", type=Path)
    p.add_argument("--json", type=Path, help="also write the rows here")
    args = p.parse_args(argv)
    for folder in (args.first, args.second):
        if not folder.is_dir():
            print(f"timing_compare.py: {folder}: not a folder of timing reports", file=sys.stderr)
            return 2
    rows = compare(args.first, args.second)
    if not rows:
        print(f"timing_compare.py: no report of {args.first} is also in {args.second}", file=sys.stderr)
        return 2
    for r in rows:
        print(f"{r['folder']:<72} {r['ratio'][0]:.4f} ± {r['relative_se'][0]:.1%}  {r['ratio'][1]:.4f} ± "
              f"{r['relative_se'][1]:.1%}  {r['second_over_first']:.4f}  rounds {r['rounds'][0]}, {r['rounds'][1]}")
    print(f"{len(rows)} folders: largest |second/first - 1| "
          f"{max(abs(r['second_over_first'] - 1) for r in rows):.2%}, largest relative SE "
          f"{max(max(r['relative_se']) for r in rows):.2%}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Compare two results trees file by file: every netCDF file of the first (run files,
summaries, the study datasets) against the file of the same path in the second, with
`sphshock compare` (every variable and coordinate bit for bit, costs and provenance
excluded). For a refactor that must leave every result as it was (issue 26).

Prints one line per file that differs or is missing, then a count per directory; exit 0
when every file has its twin and none differs, 1 otherwise.
Run: python scripts/compare_results.py BASE/results NEW/results
"""

import argparse
import contextlib
import io
import sys
from collections import Counter
from pathlib import Path

from sphshock.cli import main as sphshock


def compare(first: Path, second: Path) -> tuple[int, str]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        status = sphshock(["compare", str(first), str(second)])
    return status, out.getvalue().strip()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("first", type=Path)
    parser.add_argument("second", type=Path)
    args = parser.parse_args()
    files = sorted(p.relative_to(args.first) for p in args.first.rglob("*.nc"))
    counts, bad = Counter(), 0
    for rel in files:
        group = rel.parts[0] if len(rel.parts) > 1 else "."
        twin = args.second / rel
        if not twin.exists():
            print(f"missing in {args.second}: {rel}")
            counts[group, "missing"] += 1
            bad += 1
            continue
        status, text = compare(args.first / rel, twin)
        # sphshock compare: 0 equal, 4 differ, anything else an error (a file not readable)
        counts[group, {0: "same", 4: "differ"}.get(status, "error")] += 1
        if status:
            bad += 1
            print(f"{rel}:\n  " + text.replace("\n", "\n  "))
    extra = sorted(
        p.relative_to(args.second)
        for p in args.second.rglob("*.nc")
        if not (args.first / p.relative_to(args.second)).exists()
    )
    for rel in extra:
        print(f"only in {args.second}: {rel}")
    for group in sorted({g for g, _ in counts}):
        kinds = ("same", "differ", "missing", "error")
        parts = ", ".join(
            f"{counts[group, k]} {k}" for k in kinds if counts[group, k] or k != "error"
        )
        print(f"{group}/: {parts}")
    print(f"{len(files)} files compared, {bad} differ or are missing, {len(extra)} extra")
    return 1 if bad or extra else 0


if __name__ == "__main__":
    sys.exit(main())

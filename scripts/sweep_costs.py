"""The cost columns of a sweep against the same runs made one at a time (issue 28).

Jobs of a sweep run as threads of one Snakemake process; a run's `cpu_seconds` must be its
own (its thread's CPU time), not the process's. For every run file given, this reruns its
command (from the file's `history`) alone, in a process of its own, and compares the CPU
time the sweep recorded with the solo run's; the solo run's CPU/wall shows that it had a
core to itself. Prints a table and writes it (markdown) to --out if given.

Run: snakemake -j2 RUN.nc ... (the sweep), then
     python scripts/sweep_costs.py results/runs/.../*.nc --out costs.md
"""

import argparse
import os
import platform
import shlex
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import xarray as xr


def command_of(path: Path) -> list[str]:
    """The `sphshock run` arguments a run file was made with, but its --out."""
    history = xr.open_dataset(path).attrs["history"].splitlines()[-1]
    words = shlex.split(history.split(": ", 1)[1].rsplit(" (sphshock", 1)[0])
    words = words[words.index("run") :]
    out = words.index("--out")
    return words[:out] + words[out + 2 :]


def cpu_model() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor() or platform.machine()


def costs(path: Path) -> tuple[float, float]:
    attrs = xr.open_dataset(path).attrs
    return float(attrs["cpu_seconds"]), float(attrs["wall_seconds"])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in args.runs:
            solo_file = Path(tmp) / "solo.nc"
            command = [sys.executable, "-m", "sphshock", "-q", *command_of(path)]
            subprocess.run([*command, "--out", str(solo_file)], check=True)
            sweep_cpu, sweep_wall = costs(path)
            solo_cpu, solo_wall = costs(solo_file)
            rows.append((path, sweep_cpu, sweep_wall, solo_cpu, solo_wall))
    load = os.getloadavg()[0]
    lines = [
        f"CPU {cpu_model()}, load average {load:.2f}",
        "",
        "| run | sweep CPU s | sweep wall s | solo CPU s | solo wall s | sweep/solo CPU | "
        "solo CPU/wall |",
        "|---|---|---|---|---|---|---|",
    ]
    ratios = []
    for path, s_cpu, s_wall, o_cpu, o_wall in rows:
        ratios.append(s_cpu / o_cpu)
        name = "/".join(p.split("~")[-1] for p in path.with_suffix("").parts[-7:])
        lines.append(
            f"| {name} | {s_cpu:.3f} | {s_wall:.3f} | {o_cpu:.3f} | {o_wall:.3f} | "
            f"{s_cpu / o_cpu:.3f} | {o_cpu / o_wall:.3f} |"
        )
    lines += [
        "",
        f"sweep/solo CPU: median {statistics.median(ratios):.3f}, "
        f"range {min(ratios):.3f}-{max(ratios):.3f} over {len(ratios)} runs",
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The workflow on a copy of it: its files, Snakemake in a subprocess, its job counts, and
what the shipped config should expand to."""

import itertools
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
ENV = {
    **os.environ,
    "PATH": os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]),
}


def workflow_copy(where: Path) -> Path:
    """The workflow's files (not results/, logs/ or .snakemake/) in a fresh directory."""
    where.mkdir(parents=True, exist_ok=True)
    shutil.copy2(ROOT / "Snakefile", where / "Snakefile")
    for name in ("workflow", "config", "profiles"):
        shutil.copytree(ROOT / name, where / name)
    return where


def snakemake(workdir: Path, *args, check: bool = True, timeout: float = 300, env=None):
    proc = subprocess.run(
        SNAKEMAKE + list(args),
        cwd=workdir,
        env=env or ENV,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    output = proc.stdout + proc.stderr
    if check and proc.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed ({proc.returncode}):\n{output[-6000:]}"
        )
    return proc.returncode, output


def job_counts(output: str) -> dict:
    """The 'Job stats' table of Snakemake's output as {rule: count} (empty if none)."""
    if "Job stats:" not in output:
        return {}
    counts = {}
    for line in output.split("Job stats:", 1)[1].splitlines()[3:]:
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit():
            break
        counts[parts[0]] = int(parts[1])
    return counts


def wait_for_mark(mark: Path, proc, timeout: float = 120.0) -> None:
    """Wait until the write hook has touched `mark` (or `proc` ended, or time ran out)."""
    deadline = time.monotonic() + timeout
    while not mark.exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert mark.exists(), "the run never reached its write"


def expected_cases(config) -> set:
    """The union of the grids, computed here independently of sphshock.studies.grid."""
    out = set()
    for grid in config["grids"]:
        for layout, n, ca, a in itertools.product(
            grid["layout"], grid["n_per_length"], grid["Ca_ratio"], grid["alpha_rho"]
        ):
            if "density_ratio" in grid:
                zs = [float(f"{d / math.sqrt(ca):.12g}") for d in grid["density_ratio"]]
            else:
                zs = grid.get("impedance_ratio", [1.0])
            out |= {(layout, int(n), float(ca), float(z), float(a)) for z in zs}
    return out

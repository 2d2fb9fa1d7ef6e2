"""Benchmark of a whole sweep: its wall time against the sum of its solver times.

Runs the default sweep (config/config.yaml, `snakemake -j2`) from nothing, as a new user's
first run after the install: a fresh copy of the workflow, no results, and an empty Numba
cache (NUMBA_CACHE_DIR points at a new directory, so the compile time counts). Reports,
side by side in one run:

- the sweep's wall time; the start-up of Snakemake itself (importing it and building the
  DAG: `snakemake -n`, timed apart);
- the sum of the solver times of its cases (the time loop, `wall_seconds` of each run
  file) and of their compile times (`compile_seconds`, the first case of each kernel
  variant);
- the overhead per case: the job's wall time (its Snakemake benchmark file) less its
  solver time, median and worst; compile time shown apart.

With --compare REF, the same sweep is run a second time with the workflow files
(Snakefile, workflow/, profiles/, config/) of git commit REF, against the same installed
package: the orchestration before and after, on the same machine in the same run. The
variants run one after the other (a sweep takes both cores); the load average is
recorded before and after each.

Writes benchmarks/results/study.json and study.md.

Run: python benchmarks/bench_study.py                    (about a minute)
     python benchmarks/bench_study.py --compare 6863ed2   (the sweep before the in-process
                                                           jobs, too; about six minutes)
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

from sphshock.io import read_attributes

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
WORKFLOW_FILES = ["Snakefile", "workflow", "profiles", "config"]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def workflow_copy(where: Path, ref: str | None, repo: Path = ROOT) -> Path:
    """The workflow files of the working tree (ref None) or of git commit `ref`, in `where`."""
    where.mkdir(parents=True)
    if ref is None:
        for name in WORKFLOW_FILES:
            source = ROOT / name
            if source.is_dir():
                shutil.copytree(source, where / name)
            else:
                shutil.copy2(source, where / name)
    else:
        archive = subprocess.run(
            ["git", "archive", ref, *WORKFLOW_FILES], cwd=repo, capture_output=True, check=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(where)], input=archive, check=True)
    return where


def environment(cache: Path) -> dict:
    """The jobs' environment: this Python's bin first on PATH, a fresh Numba cache."""
    return {
        **os.environ,
        "PATH": os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]),
        "NUMBA_CACHE_DIR": str(cache),
    }


def timed(command: list[str], cwd: Path, env: dict) -> tuple[float, subprocess.CompletedProcess]:
    start = time.perf_counter()
    proc = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
    return time.perf_counter() - start, proc


def case_costs(work: Path) -> pd.DataFrame:
    """Per case: the job's wall time, the solver's time loop and its compile time."""
    rows = []
    for run in sorted((work / "results" / "runs").rglob("*.nc")):
        relative = run.relative_to(work / "results" / "runs").with_suffix(".tsv")
        job = pd.read_csv(work / "results" / "benchmarks" / "runs" / relative, sep="\t")
        attrs = read_attributes(run)
        rows.append(
            {
                "case": str(relative.with_suffix("")),
                "job_seconds": float(job["s"].iloc[0]),
                "solver_seconds": float(attrs["wall_seconds"]),
                "compile_seconds": float(attrs.get("compile_seconds", 0.0)),
            }
        )
    table = pd.DataFrame(rows)
    table["overhead_seconds"] = table.job_seconds - table.solver_seconds
    return table


def sweep(label: str, ref: str | None, scratch: Path, jobs: int, repo: Path = ROOT) -> dict:
    work = workflow_copy(scratch / label, ref, repo)
    env = environment(scratch / f"{label}-numba-cache")
    load_before = os.getloadavg()
    dag_seconds, proc = timed(SNAKEMAKE + ["-n", "-q"], work, env)
    if proc.returncode:
        raise SystemExit(f"{label}: snakemake -n failed:\n{proc.stderr[-3000:]}")
    wall, proc = timed(SNAKEMAKE + [f"-j{jobs}"], work, env)
    if proc.returncode:
        raise SystemExit(f"{label}: the sweep failed:\n{proc.stderr[-3000:]}")
    costs = case_costs(work)
    warm = work / "results" / "benchmarks" / "warm_numba_cache.tsv"
    warm_seconds = float(pd.read_csv(warm, sep="\t")["s"].iloc[0]) if warm.exists() else 0.0
    return {
        "label": label,
        "workflow": ref or "working tree",
        "cases": len(costs),
        "sweep_wall_seconds": wall,
        "snakemake_dry_run_seconds": dag_seconds,
        "warm_up_job_seconds": warm_seconds,
        "solver_seconds_sum": float(costs.solver_seconds.sum()),
        "compile_seconds_sum": float(costs.compile_seconds.sum()),
        "job_seconds_sum": float(costs.job_seconds.sum()),
        "overhead_median_seconds": float(costs.overhead_seconds.median()),
        "overhead_worst_seconds": float(costs.overhead_seconds.max()),
        "overhead_worst_case": costs.case[costs.overhead_seconds.idxmax()],
        "overhead_less_compile_worst_seconds": float(
            (costs.overhead_seconds - costs.compile_seconds).max()
        ),
        "loadavg_before": load_before,
        "loadavg_after": os.getloadavg(),
    }


def snakemake_import_seconds() -> float:
    """Importing Snakemake alone (its executor plugins run commands when they load)."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import snakemake.cli"], check=True)
    return time.perf_counter() - start


def markdown(report: dict) -> str:
    rows = report["sweeps"]
    keys = [
        ("cases", "cases", "{:d}"),
        ("sweep_wall_seconds", "sweep wall time (s)", "{:.1f}"),
        ("snakemake_dry_run_seconds", "Snakemake start-up and DAG, `-n` (s)", "{:.1f}"),
        ("warm_up_job_seconds", "warm-up job (s)", "{:.1f}"),
        ("solver_seconds_sum", "sum of solver times (s)", "{:.1f}"),
        ("compile_seconds_sum", "sum of compile times in the cases (s)", "{:.1f}"),
        ("job_seconds_sum", "sum of job wall times (s)", "{:.1f}"),
        ("overhead_median_seconds", "overhead per case, median (s)", "{:.3f}"),
        ("overhead_worst_seconds", "overhead per case, worst (s)", "{:.3f}"),
        ("overhead_less_compile_worst_seconds", "worst, less its compile time (s)", "{:.3f}"),
    ]
    lines = [
        f"# The default sweep ({report['date']}, {report['machine']})",
        "",
        f"Importing Snakemake alone: {report['snakemake_import_seconds']:.1f} s.",
        "",
        "| | " + " | ".join(f"{r['label']} ({r['workflow']})" for r in rows) + " |",
        "|---|" + "---|" * len(rows),
    ]
    for key, name, fmt in keys:
        lines.append(f"| {name} | " + " | ".join(fmt.format(r[key]) for r in rows) + " |")
    lines.append(
        "| load average before, after | "
        + " | ".join(f"{r['loadavg_before'][0]:.2f}, {r['loadavg_after'][0]:.2f}" for r in rows)
        + " |"
    )
    if len(rows) == 2:
        a, b = rows
        lines += [
            "",
            f"Sweep wall time {b['label']} / {a['label']}: "
            f"{b['sweep_wall_seconds'] / a['sweep_wall_seconds']:.2f}; median overhead "
            f"{b['overhead_median_seconds'] / a['overhead_median_seconds']:.2f}.",
        ]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--compare", metavar="REF", help="also run the workflow of commit REF")
    parser.add_argument("--repo", type=Path, default=ROOT, help="the git repository of REF")
    parser.add_argument("--jobs", type=int, default=2, help="snakemake -j (default 2)")
    parser.add_argument("--out", type=Path, default=RESULTS, help="directory for the results")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench-study-") as tmp:
        scratch = Path(tmp)
        sweeps = [sweep("now", None, scratch, args.jobs)]
        if args.compare:
            sweeps.insert(0, sweep("before", args.compare, scratch, args.jobs, args.repo))
    report = {
        "date": time.strftime("%Y-%m-%d %H:%M"),
        "machine": (
            f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
        ),
        "snakemake_import_seconds": snakemake_import_seconds(),
        "sweeps": sweeps,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "study.json").write_text(json.dumps(report, indent=1) + "\n")
    text = markdown(report)
    (args.out / "study.md").write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()

"""Mutation score of the test suite over the kernels, the exact Riemann solver and the error
measures (cosmic-ray), written to benchmarks/results/mutation/.

    pip install -r requirements-dev.txt                 # cosmic-ray 8.9.0, in the dev lock
    python scripts/mutation_score.py                    # every mutant (days on 2 cores)
    python scripts/mutation_score.py --sample 40        # a random sample per module

cosmic-ray mutates files in place, so the run works in a fresh clone of HEAD (never in
this checkout). Numba modules are tested with NUMBA_DISABLE_JIT=1, so that a mutant
costs no compilation. A mutant is killed when its tests fail or time out. The report
gives, per module, the mutants tried, killed and surviving, the score with its binomial
standard error (for a sample), and the diff of every survivor, to be killed by a new
test or explained as equivalent.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# module -> (source, test file, pytest -k expression, needs NUMBA_DISABLE_JIT)
MODULES = {
    "sph.kernels": ("sphshock/sph/kernels.py", "tests/test_kernels.py", "not run_states", True),
    "exact.riemann": (
        "sphshock/exact/riemann.py",
        "tests/test_exact.py",
        "paper_impact or star_state or mirror or identical or rarefaction or tensile "
        "or cavitation_raises or sample_gives",
        True,
    ),
    "exact.kernels": (
        "sphshock/exact/kernels.py",
        "tests/test_exact.py",
        "paper_impact or star_state or mirror or identical or rarefaction or tensile "
        "or cavitation_raises",
        True,
    ),
    "analysis.plateau_errors": (
        "sphshock/analysis/plateau_errors.py",
        "tests/test_plateau_errors.py",
        "",
        False,
    ),
}


def config(source: str, tests: str, keyword: str, timeout: float) -> str:
    command = f"{sys.executable} -m pytest -x -q -p no:cacheprovider {tests}"
    if keyword:
        command += f" -k '{keyword}'"
    return (
        f'[cosmic-ray]\nmodule-path = "{source}"\ntimeout = {timeout}\n'
        f'excluded-modules = []\ntest-command = "{command}"\n\n'
        '[cosmic-ray.distributor]\nname = "local"\n'
    )


def sample(session: Path, count: int, seed: int) -> int:
    """Keep `count` random mutants of a session (all if fewer); return how many there were."""
    with sqlite3.connect(session) as db:
        # ordered by where and how they mutate (job ids are random), so that a seed always
        # picks the same mutants of the same source
        jobs = [
            row[0]
            for row in db.execute(
                "SELECT job_id FROM mutation_specs ORDER BY start_pos_row, start_pos_col, "
                "operator_name, occurrence"
            )
        ]
        if count and count < len(jobs):
            drop = set(jobs) - set(random.Random(seed).sample(jobs, count))
            db.executemany("DELETE FROM mutation_specs WHERE job_id = ?", [(j,) for j in drop])
            db.executemany("DELETE FROM work_items WHERE job_id = ?", [(j,) for j in drop])
    return len(jobs)


def results(session: Path) -> list[dict]:
    with sqlite3.connect(session) as db:
        rows = db.execute(
            "SELECT s.operator_name, s.start_pos_row, s.definition_name, r.test_outcome, "
            "r.worker_outcome, r.diff FROM mutation_specs s JOIN work_results r "
            "ON s.job_id = r.job_id"
        ).fetchall()
    keys = ("operator", "line", "function", "test_outcome", "worker_outcome", "diff")
    return [dict(zip(keys, row, strict=True)) for row in rows]


def report(name: str, total: int, rows: list[dict], seconds: float) -> tuple[str, dict]:
    # cosmic-ray's outcomes are upper case (NORMAL, TIMEOUT; KILLED, SURVIVED, INCOMPETENT);
    # a timeout counts as killed
    tried = [r for r in rows if str(r["worker_outcome"]).lower() in ("normal", "timeout")]
    survivors = [
        r
        for r in tried
        if str(r["test_outcome"]).lower() == "survived"
        and str(r["worker_outcome"]).lower() != "timeout"
    ]
    killed = len(tried) - len(survivors)
    score = killed / len(tried) if tried else math.nan
    stderr = math.sqrt(score * (1 - score) / len(tried)) if tried and len(tried) < total else 0.0
    summary = {
        "module": name,
        "mutants": total,
        "tried": len(tried),
        "killed": killed,
        "survived": len(survivors),
        "score": score,
        "score_stderr": stderr,
        "seconds": seconds,
    }
    lines = [
        f"{name}: {killed} of {len(tried)} mutants killed ({100 * score:.1f} % +- "
        f"{100 * stderr:.1f}), of {total} in the module; {seconds:.0f} s",
        "",
    ]
    for r in sorted(survivors, key=lambda r: r["line"]):
        lines += [
            f"survived: line {r['line'] + 1} in {r['function']} ({r['operator']})",
            r["diff"] or "",
            "",
        ]
    return "\n".join(lines), summary


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sample", type=int, default=0, help="mutants per module (0: all)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--modules", nargs="+", default=list(MODULES), choices=list(MODULES))
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per mutant")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "mutation")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    summaries = []
    with tempfile.TemporaryDirectory(prefix="sphshock-mutation-") as scratch:
        clone = Path(scratch) / "repo"
        subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
        for name in args.modules:
            source, tests, keyword, no_jit = MODULES[name]
            cfg, session = clone / f"{name}.toml", clone / f"{name}.sqlite"
            cfg.write_text(config(source, tests, keyword, args.timeout))
            env = {**os.environ, "PYTHONPATH": str(clone)}
            if no_jit:
                env["NUMBA_DISABLE_JIT"] = "1"
            cr = [sys.executable, "-m", "cosmic_ray.cli"]
            subprocess.run([*cr, "init", str(cfg), str(session)], cwd=clone, env=env, check=True)
            total = sample(session, args.sample, args.seed)
            start = time.perf_counter()
            subprocess.run([*cr, "exec", str(cfg), str(session)], cwd=clone, env=env, check=True)
            text, summary = report(name, total, results(session), time.perf_counter() - start)
            (args.out / f"{name}.txt").write_text(text + "\n")
            print(text.splitlines()[0], flush=True)
            summaries.append(summary)
    (args.out / "summary.json").write_text(json.dumps(summaries, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

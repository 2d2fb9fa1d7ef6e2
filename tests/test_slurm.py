"""The workflow on a real SLURM cluster that this test starts on the machine it runs on.

scripts/slurm/start_cluster.sh installs (if missing) and starts Debian 12's slurmctld,
slurmd and munged as a single-node cluster; a small sweep then runs in a temporary copy of
the workflow through `snakemake --workflow-profile profiles/slurm` (executor slurm):

- the jobs find `python` and `sphshock` of this environment although the SLURM runs are
  started with a PATH without its bin/ (the workflow hands its own PATH to the jobs);
- every simulation case ran as its own SLURM job (the jobs of the run, listed by squeue
  with the comment the plugin gives each job: rule and wildcards), in the profile's
  partition; the aggregation rules ran locally (no SLURM job);
- the summary equals the one of the same sweep run locally (`snakemake -j2`), every
  variable but the costs (wall, CPU and compile times, memory);
- the grouping recipe of docs/slurm.md (--groups simulate=sims --group-components sims=N --cores 1),
  run at the same time in another copy on one layout's cases, puts two cases into one SLURM
  job of one CPU asking for the sum of their wall times, with the same results;
- scripts/slurm/stop_cluster.sh stops the cluster afterwards, however the test ended.

Skipped, saying why, where the machine cannot host the daemons (not root, no apt-get, not
Debian 12, the install failed, a SLURM of its own) or when SPHSHOCK_SKIP_SLURM=1.
Without SLURM accounting `sacct` fails: the run passes `--slurm-status-command squeue`
(the test cluster keeps finished jobs in squeue for MinJobAge = 600 s).
"""

import fcntl
import os
import re
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from helpers.workflow import workflow_copy

from sphshock.studies.summary import summary_differences

pytestmark = [pytest.mark.slow, pytest.mark.slurm]  # starts a SLURM cluster

ROOT = Path(__file__).resolve().parents[1]
START = ROOT / "scripts" / "slurm" / "start_cluster.sh"
STOP = ROOT / "scripts" / "slurm" / "stop_cluster.sh"
STATE = Path(os.environ.get("SPHSHOCK_SLURM_STATE", "/var/lib/sphshock-slurm"))
LOCK = Path("/var/lock/sphshock-slurm-test.lock")  # one SLURM test at a time per machine
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
ENV = {
    **os.environ,
    "PATH": os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]),
}
# The SLURM runs get a PATH without this Python's bin/ (where `sphshock` and `snakemake`
# live): their jobs find them only because the workflow puts the bin/ of the Python that
# runs Snakemake first on PATH (workflow/rules/common.smk) and sbatch --export=ALL hands
# that PATH on to every job.
_BIN = Path(sys.executable).parent
SLURM_ENV = {
    **os.environ,
    "PATH": os.pathsep.join(
        [
            p
            for p in os.environ.get("PATH", "").split(os.pathsep)
            if p and Path(p) != _BIN and Path(p).resolve() != _BIN.resolve()
        ]
        + [os.defpath]
    ),
}
PROFILE = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
# the test cluster's partition is the profile's (the plugin takes the default one if unset)
PARTITION = str(PROFILE.get("default-resources", {}).get("slurm_partition", "normal"))

# Four cases on top of config/test.yaml: two layouts x two alpha_rho, at n_l = 100.
SWEEP = {
    "grids": [
        {
            "name": "slurm",
            "layout": ["sandwich", "stack"],
            "Ca_ratio": [0.25],
            "alpha_rho": [0.0, 0.4],
            "n_per_length": [100],
        },
    ]
}
CONFIG = ["--configfile", "config/test.yaml", "slurm_sweep.yaml"]
TARGET = "results/summary.nc"
# SLURM-specific options of a run on this cluster: squeue as status command (no accounting),
# a first status check after 2 s instead of 40 s, and the job logs kept for the checks.
SLURM_OPTIONS = [
    "--workflow-profile",
    "profiles/slurm",
    "--slurm-status-command",
    "squeue",
    "--slurm-init-seconds-before-status-checks",
    "2",
    "--slurm-keep-successful-logs",
]
# The recipe of docs/slurm.md for many short cases (here 2 per job), on the sandwich layout's cases.
GROUPING = ["--groups", "simulate=sims", "--group-components", "sims=2", "--cores", "1"]
GROUPED_TARGET = "results/summary/layout~sandwich.nc"
RUN_TIMEOUT = 420


def sweep_workflow(where: Path) -> Path:
    """The workflow's files (`test_workflow.workflow_copy`) and the sweep's config."""
    workflow_copy(where)
    (where / "slurm_sweep.yaml").write_text(yaml.safe_dump(SWEEP))
    return where


def run(cmd, cwd=None, timeout=RUN_TIMEOUT + 30):
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=ENV, capture_output=True, text=True, timeout=timeout)
    return proc.returncode, proc.stdout + proc.stderr, time.perf_counter() - start


class Snakemake:
    """snakemake in workdir, started now, output to a file; killed after RUN_TIMEOUT (a lone
    SIGTERM is ignored while jobs run, hence timeout -k)."""

    def __init__(self, workdir: Path, *args, env=ENV):
        self.args, self.log = args, workdir.parent / f"{workdir.name}.snakemake.out"
        self.start = time.perf_counter()
        with open(self.log, "w") as out:
            self.proc = subprocess.Popen(
                ["timeout", "-k", "10", str(RUN_TIMEOUT), *SNAKEMAKE, *args],
                cwd=workdir,
                env=env,
                stdout=out,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
            )
        self.end = None
        threading.Thread(target=self._watch, daemon=True).start()

    def _watch(self):
        self.proc.wait()
        self.end = time.perf_counter()

    def wait(self):
        """(output, seconds) once it has ended; AssertionError if it failed."""
        try:
            code = self.proc.wait(timeout=RUN_TIMEOUT + 30)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
                self.proc.wait()
        seconds = (self.end or time.perf_counter()) - self.start
        output = self.log.read_text()
        if code != 0:
            raise AssertionError(
                f"snakemake {' '.join(self.args)} failed ({code}) after "
                f"{seconds:.0f} s:\n{output[-6000:]}\n{cluster_report()}"
            )
        return output, seconds


def cluster_report() -> str:
    """What the cluster says, for a failure message."""
    lines = []
    for cmd in (["sinfo"], ["squeue", "--states=all", "--format=%i|%j|%T|%k|%r"]):
        code, output, _ = run(cmd, timeout=30)
        lines.append(f"$ {' '.join(cmd)}\n{output}")
    log = STATE / "slurmctld.log"
    if log.exists():
        lines.append("slurmctld.log (end):\n" + "\n".join(log.read_text().splitlines()[-20:]))
    return "\n".join(lines)


def run_id(output: str) -> str:
    match = re.search(r"SLURM run ID: (\S+)", output)
    assert match, f"no SLURM run ID in the output of snakemake:\n{output[-3000:]}"
    return match.group(1)


def slurm_jobs(name: str) -> list[dict]:
    """The SLURM jobs of one Snakemake run (the plugin names every job by the run's ID)."""
    fields = ("id", "state", "comment", "partition", "cpus", "memory", "time_limit", "node")
    code, output, _ = run(
        [
            "squeue",
            "--states=all",
            "--noheader",
            "--name",
            name,
            "--format=%i|%T|%k|%P|%C|%m|%l|%N",
        ],
        timeout=30,
    )
    assert code == 0, output
    jobs = [dict(zip(fields, line.split("|"))) for line in output.splitlines() if line.strip()]
    print(f"SLURM jobs of run {name}:")
    print("  " + "|".join(fields))
    for job in jobs:
        print("  " + "|".join(job[f] for f in fields))
    return jobs


def case_runs(workdir: Path) -> dict[str, Path]:
    """The runs of a workdir by the wildcard string the plugin writes in a job's comment
    (the values of the run's path, results/runs/a~x/b~y/...nc, joined by '_')."""
    runs = {}
    base = workdir / "results" / "runs"
    for path in sorted(base.rglob("*.nc")):
        parts = path.relative_to(base).with_suffix("").parts
        runs["_".join(part.split("~", 1)[1] for part in parts)] = path
    return runs


def summary(workdir: Path, target: str = TARGET) -> xr.Dataset:
    with xr.open_dataset(workdir / target, engine="netcdf4") as ds:
        return ds.load()


def assert_same_results(slurm: xr.Dataset, local: xr.Dataset):
    """Every variable but the costs is the same (numbers bit for bit, NaN where NaN)."""
    problems, compared = summary_differences(slurm, local)
    assert not problems, problems
    return compared


# --- the cluster ---------------------------------------------------------------------------


def _pid_alive(name: str) -> bool:
    try:
        pid = int((STATE / f"{name}.pid").read_text().strip())
        return Path(f"/proc/{pid}/comm").read_text().strip() == name
    except (OSError, ValueError):
        return False


@pytest.fixture(scope="module")
def cluster():
    """A running single-node cluster; stopped afterwards (unless it ran before the test)."""
    if os.environ.get("SPHSHOCK_SKIP_SLURM") == "1":
        pytest.skip("SPHSHOCK_SKIP_SLURM=1")
    if not sys.platform.startswith("linux") or os.geteuid() != 0:
        pytest.skip(
            "the SLURM test needs root on Linux: it installs and starts slurmctld, "
            "slurmd and munged (scripts/slurm/start_cluster.sh)"
        )
    if not (shutil.which("apt-get") and shutil.which("dpkg-query")):
        pytest.skip("the SLURM test needs apt-get and dpkg (Debian 12's SLURM packages)")
    if not shutil.which("timeout"):
        pytest.skip("the SLURM test needs coreutils' timeout")
    LOCK.parent.mkdir(parents=True, exist_ok=True)
    with open(LOCK, "w") as lock:
        deadline = time.monotonic() + 600
        while True:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() > deadline:
                    pytest.fail(f"another SLURM test held {LOCK} for 10 minutes")
                time.sleep(1)
        ran_before = _pid_alive("slurmctld") and _pid_alive("slurmd")
        env = {**ENV, "SPHSHOCK_SLURM_STATE": str(STATE), "SPHSHOCK_SLURM_PARTITION": PARTITION}
        try:
            start = time.perf_counter()
            proc = subprocess.run(
                ["bash", str(START)], env=env, capture_output=True, text=True, timeout=600
            )
            output = proc.stdout + proc.stderr
            print(output)
            print(f"start_cluster.sh: {time.perf_counter() - start:.1f} s")
            if proc.returncode == 2:
                pytest.skip(
                    "this machine cannot host the test cluster: " + output.strip().splitlines()[-1]
                )
            assert proc.returncode == 0, f"start_cluster.sh failed:\n{output}"
            node = re.search(r"node (\S+) is", output).group(1)
            yield node
        finally:
            if not ran_before:
                proc = subprocess.run(
                    ["bash", str(STOP)], env=env, capture_output=True, text=True, timeout=120
                )
                print(proc.stdout + proc.stderr)
                assert proc.returncode == 0, f"stop_cluster.sh failed:\n{proc.stderr}"
                for name in ("slurmctld", "slurmd"):
                    assert not _pid_alive(name), f"{name} still runs after stop_cluster.sh"
            else:
                print("the cluster ran before this test: left running")


@pytest.fixture(scope="module")
def sweeps(cluster, tmp_path_factory):
    """Three runs at once, each in its own copy of the workflow: the sweep through SLURM, the
    sandwich layout's cases through SLURM grouped by the recipe of docs/slurm.md, and the sweep
    locally (-j2), which fills the time the SLURM runs wait for the queue. Whichever
    compiles the Numba kernels first, the others load them (a file lock)."""
    works = {
        name: sweep_workflow(tmp_path_factory.mktemp(name) / "wf")
        for name in ("slurm", "grouped", "local")
    }
    runs = {
        "slurm": Snakemake(works["slurm"], TARGET, *SLURM_OPTIONS, *CONFIG, env=SLURM_ENV),
        "grouped": Snakemake(
            works["grouped"], GROUPED_TARGET, *SLURM_OPTIONS, *GROUPING, *CONFIG, env=SLURM_ENV
        ),
        "local": Snakemake(works["local"], TARGET, "-j2", *CONFIG),
    }
    outputs, failures = {}, []
    for name, run in runs.items():
        try:
            outputs[name], seconds = run.wait()
            print(f"{name} run: {seconds:.1f} s")
        except AssertionError as err:
            failures.append(f"{name}: {err}")
    assert not failures, "\n".join(failures)
    return {
        "works": works,
        "outputs": outputs,
        "jobs": {name: slurm_jobs(run_id(outputs[name])) for name in ("slurm", "grouped")},
    }


# --- the tests -------------------------------------------------------------------------------


def test_every_case_ran_as_its_own_slurm_job(cluster, sweeps):
    work, output, jobs = (
        sweeps["works"]["slurm"],
        sweeps["outputs"]["slurm"],
        sweeps["jobs"]["slurm"],
    )
    runs = case_runs(work)
    n_cases = int(summary(work).attrs["n_cases"])
    assert len(runs) == n_cases >= 4, sorted(runs)
    assert all(job["state"] == "COMPLETED" for job in jobs), jobs
    assert all(job["node"] == cluster and job["partition"] == PARTITION for job in jobs), jobs
    simulate = [job for job in jobs if job["comment"].startswith("rule_simulate_wildcards_")]
    # one job per case, each naming its case, each case once
    assert len(simulate) == n_cases
    assert len({job["id"] for job in simulate}) == n_cases
    named = sorted(job["comment"].removeprefix("rule_simulate_wildcards_") for job in simulate)
    assert named == sorted(runs)
    assert all(job["cpus"] == "1" for job in simulate), simulate
    # and nothing else went to SLURM but the one job compiling the Numba kernels: the
    # aggregation rules are localrules
    others = [job["comment"] for job in jobs if job not in simulate]
    assert others == ["rule_warm_numba_cache"], others
    for rule in ("case_table_layout", "summarize_layout", "summarize"):
        assert f"localrule {rule}:" in output, rule
    # each job's log (kept) shows Snakemake running its case inside the allocation
    for job in simulate:
        wildcards = job["comment"].removeprefix("rule_simulate_wildcards_")
        log = work / ".snakemake" / "slurm_logs" / "rule_simulate" / wildcards / f"{job['id']}.log"
        text = log.read_text()
        path = str(runs[wildcards].relative_to(work))
        assert "--executor slurm-jobstep" in text and f"output: {path}" in text, text[-2000:]


def test_summary_equals_the_local_sweep(sweeps):
    slurm, local = summary(sweeps["works"]["slurm"]), summary(sweeps["works"]["local"])
    compared = assert_same_results(slurm, local)
    # the comparison covers the error measures and the stability outcome, and they hold
    # numbers (not only NaN)
    errors = [name for name in compared if name.endswith("_rel_error")]
    assert errors and "completed" in compared and "max_momentum_change" in compared, compared
    for name in errors:
        assert np.isfinite(slurm[name].values).any(), name
    assert (slurm["completed"] == 1).sum() == int(slurm.attrs["n_cases"])
    print(f"compared {len(compared)} variables: {', '.join(compared)}")


def test_grouping_puts_several_cases_into_one_job(cluster, sweeps):
    """The recipe of docs/slurm.md for many short cases: the sandwich layout's two cases in
    one SLURM job of 1 CPU, asking for the sum of their wall times; the same results as locally."""
    work, jobs = sweeps["works"]["grouped"], sweeps["jobs"]["grouped"]
    runs = case_runs(work)
    assert len(runs) == 2 and all(key.startswith("sandwich_") for key in runs), sorted(runs)
    assert all(job["state"] == "COMPLETED" and job["node"] == cluster for job in jobs), jobs
    grouped = [job for job in jobs if job["comment"] != "rule_warm_numba_cache"]
    assert len(grouped) == 1 and len(jobs) == 2, jobs
    job = grouped[0]
    assert job["cpus"] == "1", job
    single = {
        j["time_limit"]
        for j in sweeps["jobs"]["slurm"]
        if j["comment"].startswith("rule_simulate_wildcards_sandwich_")
    }
    assert len(single) == 1, single
    assert minutes(job["time_limit"]) == 2 * minutes(single.pop()), job
    logs = list((work / ".snakemake" / "slurm_logs").glob(f"group_*/**/{job['id']}.log"))
    assert len(logs) == 1, logs
    text = logs[0].read_text()
    for path in runs.values():
        assert f"output: {path.relative_to(work)}" in text, (path, text[-3000:])
    compared = assert_same_results(
        summary(work, GROUPED_TARGET), summary(sweeps["works"]["local"], GROUPED_TARGET)
    )
    assert "rho_mean_rel_error" in compared, compared


def minutes(limit: str) -> int:
    """A squeue time limit ([days-]hours:minutes:seconds or minutes:seconds) in minutes."""
    days, _, clock = limit.rpartition("-")
    parts = [int(x) for x in clock.split(":")]
    while len(parts) < 3:
        parts.insert(0, 0)
    hours, mins, secs = parts
    return (int(days or 0) * 24 + hours) * 60 + mins + (secs > 0)

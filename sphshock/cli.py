"""sphshock: SPH runs, exact solutions and the steps of the workflow's studies, one command.

`sphshock VERB ...` runs one case, gives the exact solution or the errors of a run, or does
one step of a study (every workflow rule calls one verb).

Results (tables, plans, listings) go to standard output; messages go through the logger
"sphshock" (`sphshock.console`) to standard error, or both to the call's own `--log` file:
progress and "wrote ..." lines at INFO, `-v` adds DEBUG lines, `-q` keeps only warnings
and errors.

Every verb validates its input first and reports a bad scene, config or setting in one
line naming the field, with exit status 2, before any work starts. Each verb imports the
library only inside its handler `cmd_<verb>`, so that a verb loads what it runs and no
more; `sphshock.sources` reads those imports to give each verb the digest of its code.
"""

from __future__ import annotations

import logging
import signal
import sys
import threading
import time

from . import cli_plumbing, console
from .checks import (
    InputError,
    check_output,
    check_time,
    read_dataset,
    read_run,
    sole_writer,
)
from .cli_parser import (
    EXIT_BAD_INPUT,
    EXIT_DIFFER,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_UNSTABLE,
    build_parser,
)
from .cli_plumbing import SUMMARY
from .scene import builtin_scenes, load_scene

log = logging.getLogger(__name__)  # "sphshock.cli", a child of console's "sphshock"


def _terminate(signum, frame):
    """SIGTERM ends the command like SIGINT does: through the writers' clean-up, so that a
    temporary file being written is removed."""
    raise SystemExit(128 + signum)


def main(argv: list[str] | None = None) -> int:
    """Run one verb; returns its exit status. Safe to call from several threads at once
    (a workflow job inside Snakemake's process): with --log, a call's text goes to its own
    file, at its own level (-v, -q)."""
    console.install()
    args = build_parser().parse_args(argv)
    console.route_warnings()
    level = args.log_level or logging.INFO
    if getattr(args, "quiet", False):  # `sphshock run --quiet` is `sphshock -q run`
        level = logging.WARNING
    # the signal handler can only be set in the main thread; a job in a worker thread is
    # stopped by Snakemake, and its writers leave only hidden temporary files
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminate) if main_thread else None
    # this call's command line, for the files it writes; forgotten when it ends
    command = console.set_command(list(sys.argv[1:] if argv is None else argv))
    try:
        with console.to_file(args.log), console.at_level(level):
            try:
                return _dispatch(args)
            except KeyboardInterrupt:
                # Ctrl-C: the writers under way have removed their temporary files (as for
                # SIGTERM), so nothing half-written is left for a rerun to trust
                if args.debug:
                    raise
                log.error(
                    "sphshock %s: interrupted (Ctrl-C); nothing half-written was left, "
                    "rerun the command to make its outputs",
                    args.command,
                )
                return EXIT_INTERRUPTED
    finally:
        console.reset_command(command)
        if main_thread:
            signal.signal(signal.SIGTERM, previous)


# matplotlib's pyplot keeps global state (its figure manager): in one process the verbs that
# draw take turns
DRAWING = threading.Lock()
DRAWING_VERBS = {"check", "figure", "accuracy", "stability-map", "treatments", "impact"}


def _dispatch(args) -> int:
    start = time.perf_counter()
    log.debug("%s", console.command())
    try:
        if args.command in DRAWING_VERBS:
            with DRAWING:
                log.debug("sphshock %s: took the drawing lock", args.command)
                code = COMMANDS[args.command](args)
        else:
            code = COMMANDS[args.command](args)
        log.debug(
            "sphshock %s: exit status %d after %.2f s",
            args.command,
            code,
            time.perf_counter() - start,
        )
        return code
    except Exception as err:
        if args.debug:
            raise
        # a bad scene, config, file or value (SceneError, StudyError and CavitationError
        # are InputErrors too)
        if isinstance(err, InputError):
            log.error("%s", err)
            return EXIT_BAD_INPUT
        if isinstance(err, BrokenPipeError):  # the reader stopped (e.g. `| head`): no error
            sys.stdout = None  # nothing more to flush into the closed pipe
            return 0
        log.error(
            "%s",
            f"internal error in sphshock {args.command}: {type(err).__name__}: {err} "
            "(run with --debug for the traceback)".replace("\n", " "),
        )
        return EXIT_INTERNAL


# --- one case ---------------------------------------------------------------------------


def case_values(pairs: list[str]) -> dict:
    """``--case AXIS=VALUE`` pairs as {axis: value}: an integer or a number where the value
    reads as one (as a study's grid writes them: n_per_length=400, alpha_rho=0.4), text
    otherwise."""
    out = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        if not sep or not name.isidentifier() or not text:
            raise InputError(f"--case {pair!r}: give AXIS=VALUE, e.g. --case layout=sandwich")
        for kind in (int, float, str):
            try:
                out[name] = kind(text)
                break
            except ValueError:
                pass
    return out


def cmd_run(args) -> int:
    scene = load_scene(args.scene, args.overrides)
    case = case_values(args.case)
    check_output(args.out, (".nc",))
    from .sph.effects import plan_effects
    from .sph.memory import check_run
    from .sph.output import run_dataset, write_run
    from .sph.solver import run

    plan = plan_effects(scene)
    check_run(scene, plan)  # a run that would not fit or not finish: refused, nothing allocated
    log.info(
        "sphshock: scene %s, %d particles per unit length, dt = %.4g, t_end = %g\neffects:\n%s",
        scene.name,
        scene.n_per_length,
        scene.time_step(),
        scene.t_end,
        plan.summary(),
    )
    with sole_writer(args.out):
        showing = console.level() <= logging.INFO
        with console.progress_bar(scene.name) as on_step:
            result = run(scene, plan, progress=console.say if showing else False, on_step=on_step)
        write_run(run_dataset(result, case), args.out, scene)
    if result.gaps and result.gaps.gaps:
        log.warning(
            "sphshock: %s; `sphshock errors %s` says whether the exact solution has it",
            result.gaps.message,
            args.out,
        )
    if not result.completed:
        log.error("%s; wrote %s (status failed)", result.failure["message"], args.out)
        return 0 if args.accept_unstable else EXIT_UNSTABLE
    log.info(
        "sphshock: wrote %s: %d steps of %d particles in %.2f s (%.2f M particle-steps/s)",
        args.out,
        result.steps,
        result.particles.count,
        result.wall_seconds,
        result.particle_steps_per_second / 1e6,
    )
    return 0


def cmd_scenes(args) -> int:
    scenes = builtin_scenes()
    width = max(map(len, scenes), default=0)
    for name, description in scenes.items():
        print(f"{name:<{width}}  {description}", file=console.out())
    return 0


def cmd_plan(args) -> int:
    scene = load_scene(args.scene, args.overrides)
    from .exact.solution import plateau_table
    from .sph.effects import plan_effects
    from .sph.memory import check_run
    from .sph.solver import estimate_cost, output_schedule

    plan = plan_effects(scene)
    memory = check_run(scene, plan)  # the calibration below runs the scene's arrays
    print(f"scene {scene.name}: {scene.description}", file=console.out())
    print("effects:", file=console.out())
    print(plan.summary(), file=console.out())
    dt, limit = scene.time_step(), scene.cfl_limit()
    rule = (
        f"adaptive (eq. 20 on every step, cfl = {scene.numerics.adaptive_cfl:g}), first"
        if scene.numerics.adaptive_cfl
        else "fixed:"
    )
    print(
        f"time step: {rule} dt = {dt:.4g}; CFL limit (20) on the initial state {limit:.4g}: "
        f"omega = {dt / limit:.3g}, margin {limit / dt:.3g}x",
        file=console.out(),
    )
    times = output_schedule(scene)
    print(f"outputs at t = {', '.join(f'{t:g}' for t in times)}", file=console.out())
    if scene.has_energy:
        from .exact.real import plan_lines
        from .scene.quantities import unit_system

        _plan_real_materials(scene, plan_lines, unit_system(scene.units))
    else:
        for t in times[1:]:
            print(f"\npredicted waves and plateaus at t = {t:g}:", file=console.out())
            print(plateau_table(scene, t), file=console.out())
    cost = estimate_cost(scene, plan)
    print(
        f"\nestimated cost: {cost['particles']} particles x {cost['steps']} steps at "
        f"{cost['ns_per_particle_step']:.0f} ns per particle-step (measured here) = "
        f"{cost['seconds']:.3g} s",
        file=console.out(),
    )
    print(f"estimated memory: {memory.summary()}", file=console.out())
    return 0


def _plan_real_materials(scene, plan_lines, system) -> None:
    """The units, each material's EoS and the predicted wave pattern (`plan_lines` of
    exact.real; `system` the scene's UnitSystem or None)."""
    if system is None:
        label = lambda kind: ""  # noqa: E731
        print("units: none (non-dimensional)", file=console.out())
    else:
        label = system.label
        kinds = ("length", "time", "velocity", "density", "pressure", "specific_energy")
        print(
            "units: " + ", ".join(f"{k.replace('_', ' ')} {label(k)}" for k in kinds),
            file=console.out(),
        )
    print("materials and predicted waves:", file=console.out())
    for line in plan_lines(scene, label):
        print(line, file=console.out())


def cmd_exact(args) -> int:
    scene = load_scene(args.scene, args.overrides)
    check_time(args.time)
    if args.out:
        check_output(args.out, (".nc",))
    from .exact.real import plan_lines, real_exact_dataset
    from .exact.solution import exact_dataset, plateau_table
    from .io import write_netcdf
    from .scene.quantities import unit_system

    if scene.has_energy:  # real materials: their fans, or the real Godunov reference
        _plan_real_materials(scene, plan_lines, unit_system(scene.units))
        ds = real_exact_dataset(scene, args.time)
        print(f"t = {args.time:g}: {ds.attrs['note']}", file=console.out())
    else:
        print(plateau_table(scene, args.time), file=console.out())
        ds = exact_dataset(scene, args.time) if args.out else None
    if args.out:
        write_netcdf(ds, args.out)
    return 0


def cmd_errors(args) -> int:
    if args.out:
        check_output(args.out, (".nc", ".csv"))
    ds = read_run(args.run)
    from .analysis.plateau_errors import compact_table, error_table, write_error_table

    table = error_table(ds, margin_h=args.margin_h)
    print(
        f"{args.run}: scene {ds.attrs.get('scene_name', '?')}, "
        f"{ds.attrs.get('status', '?')}; plateau errors relative, margin {args.margin_h:g} h",
        file=console.out(),
    )
    print(compact_table(table), file=console.out())
    if table.attrs["spurious_gap"]:
        log.warning("sphshock errors: %s: %s", args.run, table.attrs["spurious_gap"])
    if args.out:
        write_error_table(table, args.out)
    return 0


def cmd_check(args) -> int:
    scenes = [load_scene(name, args.overrides) for name in args.scenes]  # validate all first
    from .analysis.plateau_errors import compact_table, error_table, write_error_table
    from .figures.profiles import profile_figure
    from .sph.memory import check_run
    from .sph.output import run_dataset, write_run
    from .sph.solver import output_schedule, run

    for scene in scenes:
        check_run(scene)

    showing = console.level() <= logging.INFO
    for k, scene in enumerate(scenes, 1):
        with console.progress_bar(f"{scene.name} ({k}/{len(scenes)})") as on_step:
            result = run(scene, progress=console.say if showing else False, on_step=on_step)
        ds = run_dataset(result)
        stem = args.out_dir / scene.name
        write_run(ds, stem.with_suffix(".nc"), scene)
        table = error_table(ds)
        write_error_table(table, stem.with_suffix(".csv"))
        times = [t for t in output_schedule(scene) if t > 0 and t in result.times]
        profile_figure(ds, times, stem.with_suffix(".png"))
        print(
            f"\n{scene.name} (n_per_length = {scene.n_per_length}, {ds.attrs['status']}): "
            f"{stem}.nc, .csv, .png",
            file=console.out(),
        )
        print(compact_table(table.where(table.time > 0, drop=True)), file=console.out())
        if table.attrs["spurious_gap"]:
            log.warning("sphshock check: %s: %s", scene.name, table.attrs["spurious_gap"])
    return 0


# --- comparing results ------------------------------------------------------------------


def cmd_compare(args) -> int:
    from .studies.summary import summary_differences
    from .studies.summary_file import dense_layout

    first, second = (dense_layout(read_dataset(p, SUMMARY)) for p in (args.first, args.second))
    problems, compared = summary_differences(first, second)
    for line in problems:
        print(line, file=console.out())
    print(
        f"sphshock compare: {len(compared)} variables and coordinates compared, "
        f"{len(problems)} differences ({args.first} against {args.second})",
        file=console.out(),
    )
    return EXIT_DIFFER if problems else 0


# --- the verbs: these and the workflow's steps (sphshock/cli_plumbing.py) -----------------

COMMANDS = {
    name.removeprefix("cmd_").replace("_", "-"): handler
    for module in (globals(), vars(cli_plumbing))
    for name, handler in dict(module).items()
    if name.startswith("cmd_")
}

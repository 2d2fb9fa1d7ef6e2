"""The command line: `sphshock run | check | scenes | plan | exact | errors`.

Every command validates its input first and reports a bad scene or setting in
one line naming the field, with exit status 2, before any work starts.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

from .scene import SceneError, builtin_scenes, load_scene

EXIT_BAD_INPUT = 2
EXIT_UNSTABLE = 3


def _add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", help="a built-in scene name (see `sphshock scenes`) or a YAML path")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE",
                        help="override a scene field, e.g. --set n_per_length=1600 "
                             "--set numerics.alpha_rho=0.1 (repeatable)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sphshock", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="run one scene and write its netCDF output")
    _add_scene_arguments(p)
    p.add_argument("--out", required=True, type=Path, help="output netCDF path (.nc)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--accept-unstable", action="store_true",
                   help="exit 0 when the run becomes unstable (the file records the failure); "
                        f"otherwise such a run exits with status {EXIT_UNSTABLE}")

    p = sub.add_parser("check", help="run scenes and judge them against the exact solution: "
                                     "error tables and profile figures")
    p.add_argument("scenes", nargs="+", help="built-in scene names or YAML paths")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a field of every scene (repeatable)")
    p.add_argument("--out-dir", type=Path, default=Path("results/check"),
                   help="where the runs, tables (.csv) and figures (.png) go")

    sub.add_parser("scenes", help="list the built-in scenes")

    p = sub.add_parser("plan", help="print the effects plan, time step and cost of a scene")
    _add_scene_arguments(p)

    p = sub.add_parser("exact", help="print the exact plateau table of a scene at a time")
    _add_scene_arguments(p)
    p.add_argument("--time", type=float, required=True, help="time of the solution")
    p.add_argument("--out", type=Path, help="also write the exact profile as netCDF")

    p = sub.add_parser("errors", help="plateau errors of a run against the exact solution")
    p.add_argument("run", type=Path, help="a run's netCDF file")
    p.add_argument("--out", type=Path, help="write the table (.nc or .csv)")
    p.add_argument("--margin-h", type=float, default=4.0,
                   help="plateau margin in smoothing lengths (default 4)")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    warnings.formatwarning = lambda message, *a, **k: f"warning: {message}\n"
    try:
        return COMMANDS[args.command](args)
    except SceneError as err:
        print(f"error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT


def cmd_run(args) -> int:
    scene = load_scene(args.scene, args.overrides)
    if args.out.suffix != ".nc":
        raise SceneError(f"--out {args.out}: the output must be a netCDF path ending in .nc")
    from .effects import plan_effects
    from .io import run_dataset, write_netcdf
    from .solver import run

    plan = plan_effects(scene)
    if not args.quiet:
        print(f"sphshock: scene {scene.name}, {scene.n_per_length} particles per unit length, "
              f"dt = {scene.time_step():.4g}, t_end = {scene.t_end:g}\neffects:\n{plan.summary()}",
              file=sys.stderr)
    result = run(scene, plan, progress=False if args.quiet else None)
    write_netcdf(run_dataset(result), args.out)
    if not result.completed:
        print(f"error: {result.failure['message']}; wrote {args.out} (status failed)",
              file=sys.stderr)
        return 0 if args.accept_unstable else EXIT_UNSTABLE
    if not args.quiet:
        print(f"sphshock: wrote {args.out}: {result.steps} steps of {result.particles.count} "
              f"particles in {result.wall_seconds:.2f} s "
              f"({result.particle_steps_per_second / 1e6:.2f} M particle-steps/s)",
              file=sys.stderr)
    return 0


def cmd_scenes(args) -> int:
    scenes = builtin_scenes()
    width = max(map(len, scenes), default=0)
    for name, description in scenes.items():
        print(f"{name:<{width}}  {description}")
    return 0


def cmd_plan(args) -> int:
    scene = load_scene(args.scene, args.overrides)
    from .effects import plan_effects
    from .solver import estimate_cost, output_schedule

    plan = plan_effects(scene)
    print(f"scene {scene.name}: {scene.description}")
    print("effects:")
    print(plan.summary())
    dt, limit = scene.time_step(), scene.cfl_limit()
    print(f"time step: dt = {dt:.4g}; CFL limit (20) on the initial state {limit:.4g}: "
          f"omega = {dt / limit:.3g}, margin {limit / dt:.3g}x")
    times = output_schedule(scene)
    print(f"outputs at t = {', '.join(f'{t:g}' for t in times)}")
    from . import exact
    for t in times[1:]:
        print(f"\npredicted waves and plateaus at t = {t:g}:")
        print(exact.plateau_table(scene, t))
    cost = estimate_cost(scene, plan)
    print(f"\nestimated cost: {cost['particles']} particles x {cost['steps']} steps at "
          f"{cost['ns_per_particle_step']:.0f} ns per particle-step (measured here) = "
          f"{cost['seconds']:.3g} s")
    return 0


def cmd_exact(args) -> int:
    scene = load_scene(args.scene, args.overrides)
    from . import exact
    print(exact.plateau_table(scene, args.time))
    if args.out:
        from .io import write_netcdf
        write_netcdf(exact.exact_dataset(scene, args.time), args.out)
    return 0


def cmd_errors(args) -> int:
    from . import errors
    from .io import read_netcdf
    ds = read_netcdf(args.run)
    table = errors.error_table(ds, margin_h=args.margin_h)
    print(f"{args.run}: scene {ds.attrs.get('scene_name', '?')}, "
          f"{ds.attrs.get('status', '?')}; plateau errors relative, margin {args.margin_h:g} h")
    print(_compact_error_table(table))
    if args.out:
        errors.write_error_table(table, args.out)
    return 0


def _compact_error_table(table) -> str:
    """The columns a reader scans first, one line per plateau, interface, shock, profile."""
    frame = table.to_dataframe()
    columns = {"time": "t", "label": "what", "solution": "exact", "n_particles": "n",
               "rho_mean_rel_error": "rho mean", "rho_max_rel_error": "rho max",
               "p_mean_rel_error": "p mean", "u_mean_rel_error": "u mean",
               "oscillation": "oscill.", "position_error_dx": "pos err/dx",
               "l1_rho": "L1 rho", "l1_p": "L1 p"}
    frame = frame[[c for c in columns if c in frame]].rename(columns=columns)
    return frame.to_string(index=False, na_rep="", float_format=lambda v: f"{v:.3g}")


def cmd_check(args) -> int:
    scenes = [load_scene(name, args.overrides) for name in args.scenes]   # validate all first
    from . import errors
    from .figures import profile_figure
    from .io import run_dataset, write_netcdf
    from .solver import output_schedule, run

    for scene in scenes:
        result = run(scene)
        ds = run_dataset(result)
        stem = args.out_dir / scene.name
        write_netcdf(ds, stem.with_suffix(".nc"))
        table = errors.error_table(ds)
        errors.write_error_table(table, stem.with_suffix(".csv"))
        times = [t for t in output_schedule(scene) if t > 0 and t in result.times]
        profile_figure(ds, times, stem.with_suffix(".png"))
        print(f"\n{scene.name} (n_per_length = {scene.n_per_length}, {ds.attrs['status']}): "
              f"{stem}.nc, .csv, .png")
        print(_compact_error_table(table.where(table.time > 0, drop=True)))
    return 0


COMMANDS = {"check": cmd_check, "run": cmd_run, "scenes": cmd_scenes, "plan": cmd_plan, "exact": cmd_exact,
            "errors": cmd_errors}

if __name__ == "__main__":
    sys.exit(main())

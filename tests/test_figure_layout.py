"""Every figure the package draws keeps its text on the canvas.

Each function of `sphshock.figures` that saves a PNG is drawn here from small synthetic
inputs of the shapes the studies give it (a sweep summary built by
`sphshock.studies.summary.build_summary` from fake runs and fake error tables, the
accuracy study's dataset from known curves, synthetic exact runs for the profiles), once
with many panels and once with as few as the data allow (where long titles and legends are
widest against the figure). `save_figure` is wrapped in every figure module so that the
figure is inspected as it is written; the figure modules know nothing of the test.

Checked on the figure as written: every text artist drawn (titles, suptitle, axis and tick
labels, legend texts, annotations) lies inside the canvas (1 pixel of slack), and no legend
covers a panel other than its own.

Seen failing (each break made in a copy of the package, the test run against it):
- the old layout put back (the figure modules of 40fc604: `legend_below`, i.e.
  ``fig.legend(loc="lower center")`` and ``tight_layout(rect=...)``, titles not wrapped):
  both cases fail; narrow, e.g.
    errors_vs_alpha_rho.png: Text 'Layout sandwich, 100 particles per unit length: errors
    again' off the canvas at the left/right: x -406..958, y 594..635 (canvas 552 x 648)
    errors_vs_alpha_rho.png: Text 'density: mean relative error on the plateau' off the
    canvas at the left: x -175..104, y 54..68 (canvas 552 x 648)
  and the same for errors_vs_resolution, momentum_drift, stability_map ('not run' at the
  right), stability_map_figure and the treatments figure; wide, the treatments figure's
  title (x -49..1249 on a canvas 1200 wide) and its last legend line;
- `legend_below` put back in `errors_vs_alpha_rho` alone: narrow fails, its six legend
  texts off the canvas at the left and the right (as above);
- `figure_legend` at ``loc="lower center"`` instead of ``"outside lower center"`` (no room
  made for it): every figure legend is reported, e.g. "errors_vs_alpha_rho.png: the figure
  legend (6 entries) covers the panel 'Ca ratio 100, impedance ratio 1 (density ratio 10)'".
"""

from __future__ import annotations

import contextlib
import inspect
import math
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pytest
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.text import Text

from sphshock.figures import accuracy, profiles, stability, style, summary, treatments
from sphshock.studies import accuracy as ac
from sphshock.studies import accuracy_summary
from sphshock.studies import grid as st
from sphshock.studies import stability as stab
from sphshock.studies import summary as sm
from sphshock.studies import treatments as tr

TOLERANCE = 1.0  # pixels
FIGURE_MODULES = (accuracy, profiles, stability, style, summary, treatments)


# --- the check --------------------------------------------------------------------------------


def _describe(artist) -> str:
    text = " ".join(artist.get_text().split())
    return f"{type(artist).__name__} {text[:60]!r}"


def _panel(ax, k=None) -> str:
    name = " ".join((ax.get_title() or ax.get_ylabel()).split())[:50]
    return repr(name) if name else f"number {k}"


def layout_problems(fig, drawn: list, renderer) -> list[str]:
    """What lies off the canvas of a figure, or where a figure legend covers a panel.

    `drawn`: the Text artists drawn; measured with the renderer that drew them, at once (the
    texts of legends and other offset boxes are placed in pixels of that drawing)."""
    canvas = fig.bbox
    problems = []
    for artist in dict.fromkeys(drawn):
        box = artist.get_window_extent(renderer)
        clip = artist.get_clip_box() if artist.get_clip_on() else None
        if clip is not None:
            box = type(box).intersection(box, clip)
            if box is None:
                continue
        sides = [
            name
            for name, out in (
                ("left", box.x0 < canvas.x0 - TOLERANCE),
                ("right", box.x1 > canvas.x1 + TOLERANCE),
                ("bottom", box.y0 < canvas.y0 - TOLERANCE),
                ("top", box.y1 > canvas.y1 + TOLERANCE),
            )
            if out
        ]
        if sides:
            problems.append(
                f"{_describe(artist)} off the canvas at the {'/'.join(sides)}: "
                f"x {box.x0:.0f}..{box.x1:.0f}, y {box.y0:.0f}..{box.y1:.0f} "
                f"(canvas {canvas.width:.0f} x {canvas.height:.0f})"
            )
    # a legend, the figure's or a panel's (some sit below their panel), covers no other panel
    panels = [ax for ax in fig.axes if ax.get_visible()]
    legends = [(legend, None) for legend in fig.legends]
    legends += [(ax.get_legend(), ax) for ax in panels if ax.get_legend() is not None]
    for legend, owner in legends:
        box = legend.get_window_extent(renderer).padded(-TOLERANCE)
        for k, ax in enumerate(panels):
            if ax is not owner and box.overlaps(ax.get_window_extent(renderer)):
                whose = "the figure legend" if owner is None else f"the legend of {_panel(owner)}"
                problems.append(
                    f"{whose} ({len(legend.texts)} entries) covers the panel {_panel(ax, k)}"
                )
    return problems


@contextlib.contextmanager
def checking_saves():
    """The layout problems of every figure saved meanwhile, by file name.

    `save_figure` of every figure module is wrapped: it saves as before, while `Text.draw`
    records what is drawn and the figure is inspected at the end of its drawing."""
    original_save = style.save_figure
    found: dict[str, list[str]] = {}

    def checking_save(fig, path, *args, **kwargs):
        drawn, problems = [], []
        draw_text, draw_figure = Text.draw, Figure.draw

        def recording_draw(self, renderer):
            if self.get_visible() and self.get_text().strip():
                drawn.append(self)
            return draw_text(self, renderer)

        def checking_draw(self, renderer):
            draw_figure(self, renderer)
            if self is fig:
                assert drawn, "nothing was drawn"
                problems.append(layout_problems(fig, drawn, renderer))
                drawn.clear()

        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(Text, "draw", recording_draw)
            patch.setattr(Figure, "draw", checking_draw)
            saved = original_save(fig, path, *args, **kwargs)
        assert problems, "the figure was not drawn"
        found[Path(path).name] = problems[-1]  # of the drawing written (savefig may draw twice)
        return saved

    with pytest.MonkeyPatch.context() as patch:
        for name, module in list(sys.modules.items()):
            if name.startswith("sphshock.figures") and (
                getattr(module, "save_figure", None) is original_save
            ):
                patch.setattr(module, "save_figure", checking_save)
        yield found


@pytest.fixture()
def checked():
    with checking_saves() as found:
        yield found


# --- a small sweep from fake runs ----------------------------------------------------------------

LONG_NAMES = {
    "rho_mean_rel_error": "relative error of the mean density on the plateau",
    "p_mean_rel_error": "relative error of the mean pressure on the plateau",
    "p_max_rel_error": "largest relative error of the pressure on the plateau",
    "oscillation": "largest |p - p_exact| near an interface, relative",
    "l1_rho": "L1 error of the density profile, relative",
    "position_error_dx": "shock position error in initial particle spacings",
}
KINDS = ("plateau", "plateau", "interface", "shock", "profile")


def fake_run(path: Path, case: st.Case, completed: bool) -> Path:
    """A run file with the attributes and histories the summary and the figures read."""
    times = np.array([0.0, 0.1, 0.2] if completed else [0.0, 0.1])
    n, steps = 3 * case.n_per_length, 2 * case.n_per_length
    wall = 1e-7 * n * steps * (1 + case.alpha_rho)
    t = np.linspace(0.01, times[-1], 12)
    ds = xr.Dataset(
        {
            "x": (("time", "particle"), np.tile(np.arange(4) / 4, (times.size, 1))),
            "momentum_change_history": ("step", 1e-16 * (1 + 3 * t) * (1 + case.Ca_ratio)),
            "time_history": ("step", t),
            "energy": ("time", np.linspace(1.0, 0.99, times.size)),
            "energy_history": ("step", np.linspace(1.0, 0.99, t.size)),
        },
        coords={"time": times, "particle": np.arange(4), "step": np.arange(t.size)},
        attrs={
            "completed": int(completed),
            "status": "completed" if completed else "failed",
            "failure_criterion": "" if completed else "density rho <= 0",
            "failure_time": np.nan if completed else 0.15,
            "wall_seconds": wall,
            "cpu_seconds": 0.9 * wall,
            "compile_seconds": 0.3,
            "peak_rss_mb": 200.0,
            "particle_steps_per_second": n * steps / wall,
            "n_particles": n,
            "n_steps": steps,
            "dt": 1e-3,
            # read back by fake_error_table
            "fake_n": case.n_per_length,
            "fake_alpha": case.alpha_rho,
            "fake_ratio": case.density_ratio,
            "fake_form": {"paper": 1.0, "volume": 0.6, "delta": 0.8}[case.mass_flux_form],
        },
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="netcdf4")
    return path


def fake_error_table(ds, margin_h=4.0):
    """An error table like analysis.plateau_errors' (the real measure names), errors
    falling like 1/n and growing with alpha_rho and the density contrast."""
    a = ds.attrs
    level = (
        (30.0 / a["fake_n"])
        * (1 + a["fake_alpha"])
        * a["fake_form"]
        * (1 + abs(math.log10(a["fake_ratio"])))
    )
    rows = []
    for t in ds["time"].values:
        for k, kind in enumerate(KINDS):
            row = {
                "time": t,
                "plateau": k,
                "kind": kind,
                "label": f"{kind} {k}",
                "n_particles": 20,
                "headline": int(kind == "plateau"),
                "exact_rho": 1.64,
            }
            for m, name in enumerate(LONG_NAMES):
                wanted = {
                    "oscillation": "interface",
                    "position_error_dx": "shock",
                    "l1_rho": "profile",
                }.get(name, "plateau")
                row[name] = level * (1 + m) * (1 + t) * (1 + k) if kind == wanted else np.nan
            rows.append(row)
    table = xr.Dataset.from_dataframe(pd.DataFrame(rows).rename_axis("row"))
    for name in table.variables:
        table[name].attrs.update(long_name=LONG_NAMES.get(name, name), units="1")
    return table


def sweep_cases(wide: bool) -> list[tuple[st.Case, bool]]:
    """(case, completed): with `wide`, two layouts of several materials, treatments and the
    riemann scheme, two points at three resolutions; otherwise one layout, one material, one
    point at three resolutions (the narrowest figures)."""
    cases = []
    combos = [(0.25, 1.0), (0.25, 0.1), (4.0, 1.0), (100.0, 1.0)] if wide else [(0.25, 1.0)]
    layouts = ("sandwich", "stack") if wide else ("sandwich",)
    for layout in layouts:
        for ca, z in combos:
            for alpha in (0.0, 0.4, 0.8):
                cases.append((st.Case(layout, 100, ca, z, alpha), not (ca == 100 and alpha == 0)))
    resolved = [0.4, 0.0] if wide else [0.4]
    for n in (200, 400):
        for alpha in resolved:
            cases.append((st.Case("sandwich", n, 0.25, 1.0, alpha), True))
    if wide:
        for n in (100, 200, 400):
            for form in ("volume", "delta"):
                cases.append((st.Case("sandwich", n, 0.25, 1.0, 0.4, mass_flux_form=form), True))
            cases.append((st.Case("sandwich", n, 0.25, 1.0, 1.0, scheme="riemann"), n > 100))
    return cases


def build_sweep(where: Path, wide: bool) -> tuple[xr.Dataset, list[Path]]:
    rows, runs = [], []
    for case, ok in sweep_cases(wide):
        run = fake_run(where / case.run_path, case, ok)
        bench = where / case.benchmark_path
        bench.parent.mkdir(parents=True, exist_ok=True)
        bench.write_text(
            "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
            f"{2 + 1e-5 * case.n_per_length**2:.3f}\t0:00:02\t230.5\t1\t1\t1\t0\t0\t90\t1.9\n"
        )
        rows.append({**case.params(), "run": str(run), "benchmark": str(bench)})
        runs.append(run)
    ds, _ = sm.build_summary(pd.DataFrame(rows), error_table=fake_error_table, log=lambda s: None)
    return ds, runs


@pytest.fixture(scope="module", params=["wide", "narrow"])
def data(request, tmp_path_factory):
    """The inputs of every figure: `wide`, the many-panel ones; `narrow`, as few panels as the
    data allow (for the figures whose width follows the data)."""
    from helpers.synthetic import synthetic_run

    wide = request.param == "wide"
    ds, runs = build_sweep(tmp_path_factory.mktemp(f"sweep-{request.param}"), wide)
    table = stab.classify(ds)
    return {
        "wide": wide,
        "summary": ds,
        "runs": runs,
        "classified": table,
        "limits": stab.limits(table),
        "treatments": tr.case_measures(ds),
        "accuracy": accuracy_dataset() if wide else None,
        "run": synthetic_run("zisis2013", [0.2], ["n_per_length=100"]) if wide else None,
    }


# --- the accuracy study from known curves ---------------------------------------------------------


def accuracy_dataset() -> xr.Dataset:
    """One scene x two alpha_rho x four resolutions with error ~ c n^-q and time ~ n^2 (as in
    tests/test_accuracy.py), and effect runs at two resolutions (one effect unstable). The
    accuracy figures are as wide whatever the data: more scenes or variants add rows."""
    n = np.array([100, 200, 400, 800])
    alphas = np.array([0.0, 0.4])
    dims = ("scene", "alpha_rho", "n_per_length")
    base = (1 + alphas[:, None]) * n.astype(float) ** -(0.5 + alphas[:, None])
    err = base[None, :, :, None] * np.array([1.0, 3.0, 0.5, 2.0])
    wall = 1e-6 * n**2 * (1 + 0.1 * alphas[:, None])[None]
    curves = xr.Dataset(
        {
            "error": ((*dims, "measure"), err),
            "wall_seconds": (dims, wall),
            "cpu_seconds": (dims, 0.9 * wall),
            "job_wall_seconds": (dims, wall + 2.0),
            "completed": (dims, np.ones(wall.shape)),
            "n_particles": (dims, np.broadcast_to(3.0 * n, wall.shape).copy()),
            "n_steps": (dims, np.broadcast_to(2.0 * n, wall.shape).copy()),
        },
        coords={
            "scene": ["sandwich"],
            "alpha_rho": alphas,
            "n_per_length": n,
            "measure": list(ac.MEASURES),
        },
    )
    ds = accuracy_summary.add_analysis(curves, thresholds=[0.01, 0.003, 0.0001], fit_min_n=0)
    records = []
    for effect_n in (200, 400):
        for off in (ac.BASELINE, *ac.SWITCHES):
            ok = off != "viscosity"
            ratio = 1.0 if off == ac.BASELINE else 0.8
            record = {
                "variant": "paper_impact",
                "n_per_length": effect_n,
                "off": off,
                "completed": int(ok),
                "failure_time": np.nan if ok else 0.05,
                "failure_step": np.nan if ok else 12.0,
                "failure_criterion": "" if ok else "particle order lost",
                "effects_used": "all",
                "timing_repeats": 3,
                "wall_seconds": 1.0 if ok else np.nan,
                "cpu_seconds": 0.9 if ok else np.nan,
                "job_wall_seconds": 2.5,
                "job_cpu_seconds": 2.0,
                "job_max_rss_mb": 200.0,
                "particle_steps_per_second": 1e7,
                "n_steps": 400,
                "time_ratio": ratio if ok else np.nan,
                "cpu_time_ratio": 0.9 * ratio if ok else np.nan,
            }
            for m, measure in enumerate(ac.MEASURES):
                record[f"error_{measure}"] = 0.01 * (1 + m) if ok else np.nan
                record[f"error_change_{measure}"] = 0.001 * m if ok else np.nan
            records.append(record)
    effects = accuracy_summary.effects_dataset(pd.DataFrame(records))
    ds = xr.merge([ds, effects], combine_attrs="drop_conflicts")
    return accuracy_summary.finish(ds, "rho", "plateau_mean", 4.0)


# --- the figures ----------------------------------------------------------------------------------


# file name: (the function, how it is drawn from `data`, drawn from the narrow data too)
FIGURES = {
    "profile_figure.png": (
        "profiles.profile_figure",
        lambda d, path: profiles.profile_figure(d["run"], None, path),
        False,
    ),
    "wave_diagram.png": (
        "profiles.wave_diagram",
        lambda d, path: profiles.wave_diagram("zisis2013", path),
        False,
    ),
    "errors_vs_alpha_rho.png": (
        "summary.errors_vs_alpha_rho",
        lambda d, path: summary.errors_vs_alpha_rho(d["summary"], "sandwich", 100, path),
        True,
    ),
    "errors_vs_resolution.png": (
        "summary.errors_vs_resolution",
        lambda d, path: summary.errors_vs_resolution(d["summary"], path),
        True,
    ),
    "cost_vs_resolution.png": (
        "summary.cost_vs_resolution",
        lambda d, path: summary.cost_vs_resolution(d["summary"], path),
        True,
    ),
    "stability_map.png": (
        "summary.stability_map",
        lambda d, path: summary.stability_map(d["summary"], 100, path),
        True,
    ),
    "momentum_drift.png": (
        "summary.momentum_drift",
        lambda d, path: summary.momentum_drift(d["runs"], path),
        True,
    ),
    "stability_map_figure.png": (
        "stability.stability_map_figure",
        lambda d, path: stability.stability_map_figure(d["classified"], d["limits"], path),
        True,
    ),
    "treatments_work_precision.png": (
        "treatments.work_precision_figure",
        lambda d, path: treatments.work_precision_figure(d["treatments"], path),
        True,
    ),
    # the accuracy study's figures are as wide whatever the data
    "work_precision_figure.png": (
        "accuracy.work_precision_figure",
        lambda d, path: accuracy.work_precision_figure(d["accuracy"], path),
        False,
    ),
    "cost_figure.png": (
        "accuracy.cost_figure",
        lambda d, path: accuracy.cost_figure(d["accuracy"], path),
        False,
    ),
    "effects_figure.png": (
        "accuracy.effects_figure",
        lambda d, path: accuracy.effects_figure(d["accuracy"], path),
        False,
    ),
}


def figure_functions() -> set[str]:
    """module.function of every function in sphshock/figures/ that saves a figure."""
    found = set()
    for module in FIGURE_MODULES:
        for name, function in inspect.getmembers(module, inspect.isfunction):
            if function.__module__ == module.__name__ and "save_figure(" in inspect.getsource(
                function
            ):
                found.add(f"{module.__name__.rpartition('.')[2]}.{name}")
    return found - {"style.save_figure"}


def test_every_figure_function_is_drawn_here():
    assert figure_functions() == {function for function, _, _ in FIGURES.values()}


def test_every_figure_keeps_its_text_on_the_canvas(data, checked, tmp_path):
    assert matplotlib.get_backend().lower() == "agg"
    names = [name for name, (_, _, narrow) in FIGURES.items() if data["wide"] or narrow]
    for name in names:
        FIGURES[name][1](data, tmp_path / name)
    assert sorted(checked) == sorted(names)
    assert all((tmp_path / name).stat().st_size > 10_000 for name in names)
    problems = [f"{name}: {p}" for name, found in checked.items() for p in found]
    assert not problems, "\n".join(problems)


def test_a_figure_says_what_made_it(tmp_path):
    """The PNG's text chunks: the package and its commit, the command line, the time."""
    from PIL import Image

    from sphshock.io import code_version

    plt = style.pyplot()
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    path = style.save_figure(fig, tmp_path / "f.png")
    text = Image.open(path).text
    assert text["Software"].startswith(f"sphshock {code_version()}; Python ")
    assert text["Source"] == "sphshock figure" and text["Creation Time"]

"""Vector figures (issue 29): the config's figure_format names every figure the workflow
draws, and the drawing verbs write the format their output's suffix names."""

import re

import pytest
from helpers.workflow import snakemake, workflow_copy

from sphshock.cli import EXIT_BAD_INPUT, main
from sphshock.figures import style

RUN = ["--set", "n_per_length=50", "--set", "t_end=0.02", "--set", "output_times=[0.01]"]
MAGIC = {".png": b"\x89PNG", ".pdf": b"%PDF", ".svg": b"<?xml"}


# Broken once: save_figure's metadata for .pdf left out (None). Printed:
#   AssertionError: assert b'sphshock ' in b'%PDF-1.4\n%\xac\xdc ...
# and the suffix check of `sphshock figure` back at (".png",): the .pdf call exited 2.
def test_a_figure_verb_writes_the_format_of_its_suffix(tmp_path, capsys):
    run = tmp_path / "run.nc"
    assert main(["-q", "run", "zisis2013", "--out", str(run), *RUN]) == 0
    for suffix, magic in MAGIC.items():
        out = tmp_path / f"profiles{suffix}"
        argv = ["-q", "figure", "paper-profiles", str(run), "--times", "0.01", "--out", str(out)]
        assert main(argv) == 0, capsys.readouterr().err
        data = out.read_bytes()
        assert data.startswith(magic), data[:20]
        if suffix != ".png":  # what made it, in the file's own metadata
            assert b"sphshock " in data
    out = tmp_path / "profiles.jpg"
    argv = ["figure", "paper-profiles", str(run), "--times", "0.01", "--out", str(out)]
    assert main(argv) == EXIT_BAD_INPUT
    assert ".png or .pdf or .svg" in capsys.readouterr().err and not out.exists()


def test_save_figure_names_the_command_in_a_vector_file(tmp_path):
    plt = style.pyplot()
    for suffix in (".pdf", ".svg"):
        fig, ax = plt.subplots()
        ax.plot([0, 1], [0, 1])
        data = style.save_figure(fig, tmp_path / f"f{suffix}").read_bytes()
        assert b"sphshock figure" in data and b"sphshock " in data


# Broken once: FIGURE_SUFFIX in common.smk fixed at ".png". Printed:
#   AssertionError: figure outputs not .svg: ['results/figures/stability_map.png', ...
@pytest.mark.slow
def test_the_config_names_every_figure_of_the_workflow(tmp_path):
    work = workflow_copy(tmp_path / "wf")
    args = ["-n", "--configfile", "config/test.yaml", "--config", "figure_format=svg"]
    _, output = snakemake(work, *args)
    figures = re.findall(r"output: (\S*figures/\S+)", output)
    assert figures, output[-3000:]
    assert all(f.endswith(".svg") for f in figures), f"figure outputs not .svg: {figures}"
    code, output = snakemake(work, "-n", "--config", "figure_format=gif", check=False)
    assert code != 0 and "figure_format" in output and "'png'" in output, output[-2000:]

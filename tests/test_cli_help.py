"""The first screen of `sphshock --help` (issue 29): the verbs a user types are listed, the
steps the workflow's rules call are named in one paragraph below them; `--help-all` lists
every verb. The user's verbs are those handled in `sphshock.cli`, the steps those handled
in `sphshock.cli_plumbing`."""

import argparse
import re

import pytest

from sphshock import cli, cli_plumbing
from sphshock.cli_parser import USER_VERBS, build_parser


def help_of(argv, capsys, monkeypatch) -> str:
    monkeypatch.setenv("COLUMNS", "100")
    with pytest.raises(SystemExit) as stop:
        cli.main(argv)
    assert stop.value.code == 0
    return capsys.readouterr().out


def listed(text: str) -> list[str]:
    """The verbs of the help's listing: the lines under "positional arguments" that start
    with four spaces and a name."""
    block = text.split("positional arguments:")[1].split("options:")[0]
    return re.findall(r"^ {4}([a-z][a-z-]*)", block, flags=re.M)


def every_verb() -> list[str]:
    action = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return list(action.choices)


def handled_in(module) -> set[str]:
    return {n.removeprefix("cmd_").replace("_", "-") for n in vars(module) if n.startswith("cmd_")}


def test_the_user_verbs_are_those_of_cli_and_the_steps_those_of_cli_plumbing():
    assert set(USER_VERBS) == handled_in(cli)
    assert set(every_verb()) - set(USER_VERBS) == handled_in(cli_plumbing)


# Broken once: `verb` gave every subparser its help= (as before). Printed: AssertionError:
# assert ['run', 'check', ..., 'cases', 'warm-kernels', ...] == ['run', 'check', ...]
def test_help_lists_the_user_verbs_and_names_the_steps(capsys, monkeypatch):
    text = help_of(["--help"], capsys, monkeypatch)
    assert listed(text) == list(USER_VERBS)
    steps = [v for v in every_verb() if v not in USER_VERBS]
    paragraph = " ".join(text.split("workflow steps")[1].split("exit status:")[0].split())
    assert paragraph.endswith(", ".join(steps)), paragraph
    assert len(text.splitlines()) <= 40  # one screen


# Broken once: `--help-all` printed `build_parser()` (not show_all=True). Printed:
# AssertionError: assert ['run', 'check', 'scenes', ...] == ['run', ..., 'cases', ...]
def test_help_all_lists_every_verb(capsys, monkeypatch):
    text = help_of(["--help-all"], capsys, monkeypatch)
    assert listed(text) == every_verb()
    assert "workflow steps (" not in text

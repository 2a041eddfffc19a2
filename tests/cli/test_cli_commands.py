"""Every subcommand the command line names has its module; a missing one fails loudly."""

import pytest

from cc_drake import cli


def test_every_command_is_registered():
    parser = cli.build_parser()
    (commands,) = [action for action in parser._subparsers._group_actions]
    assert tuple(commands.choices) == cli._COMMANDS


def test_a_command_without_a_module_is_an_import_error(monkeypatch):
    monkeypatch.setattr(cli, "_COMMANDS", (*cli._COMMANDS, "no_such_command"))
    with pytest.raises(ModuleNotFoundError, match="cc_drake.cli.no_such_command"):
        cli.build_parser()

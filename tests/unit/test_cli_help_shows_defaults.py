"""Every --help says the default of each option that has one, where the label files come from
when no file is named, and names only options its own command has. A newcomer read
"--classes CLASSES  predefined classes file" with no word of which file is used without it,
"--every EVERY  keep every N-th frame" with no default, and calibrate's "--interpolate bridges
pose gaps" in a command that has no --interpolate."""

from __future__ import annotations

import argparse
import re

from test_cli_help import _subparsers, every_parser

NO_DEFAULT = (argparse._StoreTrueAction, argparse._StoreFalseAction, argparse._HelpAction,
              argparse._SubParsersAction, argparse._VersionAction, argparse._CountAction)


def _help(p: argparse.ArgumentParser, action: argparse.Action) -> str:
    return p._get_formatter()._expand_help(action) if action.help else ""


def test_every_option_with_a_default_says_it(monkeypatch):
    untold = []
    for prog, p in every_parser(monkeypatch).items():
        for action in p._actions:
            if isinstance(action, NO_DEFAULT) or action.default is None \
                    or action.default is argparse.SUPPRESS or action.default == []:
                continue
            if "default" not in _help(p, action):
                untold.append(f"{prog} {'/'.join(action.option_strings) or action.dest}: "
                              f"default {action.default!r} not said")
    assert untold == []


def test_label_files_say_which_file_is_used_without_them(monkeypatch):
    untold = []
    for prog, p in every_parser(monkeypatch).items():
        for action in p._actions:
            if {"--classes", "--predicates", "--inverses"} & set(action.option_strings):
                text = _help(p, action)
                if "default" not in text:
                    untold.append(f"{prog} {action.option_strings[0]}: {text!r}")
    assert untold == []


def test_help_names_only_options_of_its_own_command(monkeypatch):
    foreign = []
    for prog, p in every_parser(monkeypatch).items():
        own = {s for a in p._actions for s in a.option_strings}
        for sub in _subparsers(p).values():  # a group's description may name its commands'
            own |= {s for a in sub._actions for s in a.option_strings}
        texts = [p.description or "", p.epilog or ""] + [_help(p, a) for a in p._actions]
        for text in texts:
            for name in re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", text):
                if name not in own:
                    foreign.append(f"{prog}: mentions {name}")
    assert foreign == []

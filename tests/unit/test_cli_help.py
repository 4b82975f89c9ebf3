"""Every subcommand's --help describes every option and positional in one line, in plain text."""

from __future__ import annotations

import argparse

import pytest

from labelimg_rel import cli
from labelimg_rel.cli import common


class _Caught(BaseException):
    """Raised instead of parsing, carrying the parser a command built (BaseException: the
    commands' own error handlers must not swallow it)."""

    def __init__(self, parser: argparse.ArgumentParser) -> None:
        super().__init__(parser.prog)
        self.parser = parser


def _parser_of(command, argv: list[str], monkeypatch) -> argparse.ArgumentParser:
    def caught(self, *_args, **_kwargs):
        raise _Caught(self)

    monkeypatch.setattr(common.Parser, "parse_args", caught)
    with pytest.raises(_Caught) as info:
        command(argv)
    return info.value.parser


def _subparsers(p: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    out: dict[str, argparse.ArgumentParser] = {}
    for action in p._actions:
        if isinstance(action, argparse._SubParsersAction):
            out.update(action.choices)
    return out


def every_parser(monkeypatch) -> dict[str, argparse.ArgumentParser]:
    """prog -> parser for the window and every command and sub-action, as each command builds
    it (a sub-action that builds its own parser, like ``poses topics``, is asked for it)."""
    found = {"labelimg-rel": cli._gui_parser()}
    for name, command in cli.COMMANDS.items():
        top = _parser_of(command, [], monkeypatch)
        found[top.prog] = top
        for sub_name, sub in _subparsers(top).items():
            own = _parser_of(command, [sub_name], monkeypatch)
            real = own if own.prog != top.prog else sub
            found[real.prog if real is own else sub.prog] = real
            assert name in real.prog
    return found


def test_every_option_and_positional_has_a_one_line_description(monkeypatch):
    parsers = every_parser(monkeypatch)
    assert {"labelimg-rel export vg", "labelimg-rel import vg", "labelimg-rel poses check",
            "labelimg-rel poses topics", "labelimg-rel demo", "labelimg-rel convert",
            "labelimg-rel check", "labelimg-rel suggest", "labelimg-rel propagate",
            "labelimg-rel calibrate", "labelimg-rel extract", "labelimg-rel stats"} <= set(parsers)
    bare = []
    for prog, p in parsers.items():
        if not (p.description or "").strip():
            bare.append(f"{prog}: no description")
        for action in p._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            names = "/".join(action.option_strings) or action.dest
            if isinstance(action, argparse._SubParsersAction):
                for choice in action._choices_actions:
                    if not (choice.help or "").strip():
                        bare.append(f"{prog} {choice.dest}: no help")
            help_text = action.help if action.help is not argparse.SUPPRESS else "x"
            if not (help_text or "").strip():
                bare.append(f"{prog} {names}: no help")
            elif "\n" in help_text:
                bare.append(f"{prog} {names}: help spans lines")
    assert bare == []


def test_help_prints_no_rest_backticks(monkeypatch):
    quoted = [prog for prog, p in every_parser(monkeypatch).items() if "`" in p.format_help()]
    assert quoted == []

"""The README is a promise: every option its command synopses name is one the command takes,
and every shortcut in its key table is bound in the window."""

import re
from pathlib import Path

import pytest
from PyQt5.QtWidgets import QAction

from labelimg_rel.cli import COMMANDS, main

README = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
TWO_WORD = {"export", "import", "poses"}  # commands whose second word names the action


def _synopses() -> list[tuple[tuple[str, ...], str]]:
    """(command words, the synopsis text with its continuation lines) from the code blocks."""
    out: list[tuple[tuple[str, ...], str]] = []
    for block in re.findall(r"```(?:bash)?\n(.*?)```", README, flags=re.S):
        for line in block.splitlines():
            if line.startswith("labelimg-rel"):
                words = line.split()[1:]
                if words and words[0] in COMMANDS:
                    cmd = tuple(words[:2]) if words[0] in TWO_WORD else (words[0],)
                else:
                    cmd = ()  # the window
                out.append((cmd, line))
            elif line.startswith(" ") and out and line.strip().startswith("["):
                out[-1] = (out[-1][0], out[-1][1] + " " + line)
    return out


def _help(cmd: tuple[str, ...], capsys) -> str:
    with pytest.raises(SystemExit):
        main([*cmd, "--help"])
    return capsys.readouterr().out


def test_every_option_in_the_readme_exists(capsys):
    synopses = _synopses()
    assert len(synopses) >= 20
    missing = []
    helps: dict[tuple[str, ...], str] = {}
    for cmd, text in synopses:
        if cmd not in helps:
            helps[cmd] = _help(cmd, capsys)
        for option in re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", text.split("#")[0]):
            if option not in helps[cmd]:
                missing.append(f"labelimg-rel {' '.join(cmd)} {option}")
    assert missing == []


def test_every_key_in_the_key_table_is_bound(make_window):
    table = re.search(r"\| Key \| Action \| Key \| Action \|\n(.*?)\n\n", README, flags=re.S)
    assert table is not None
    keys = []
    for row in table.group(1).splitlines()[1:]:
        cells = [c.strip() for c in row.strip("|").split("|")]
        for cell in cells[0::2]:
            for part in re.split(r"\s*[/,]\s*", cell):
                if re.fullmatch(r"(Ctrl\+)?(Shift\+)?([A-Z]|[=\-]|Space|Del)", part):
                    keys.append(part)  # Qt spells them as the README does
    assert len(keys) >= 20, keys
    window = make_window()
    bound = {seq.toString() for act in window.findChildren(QAction) for seq in act.shortcuts()}
    assert sorted(set(keys) - bound) == []

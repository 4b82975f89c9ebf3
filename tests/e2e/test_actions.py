"""The window's commands are one typed object: each is in a menu found by name, and no two
commands share a key (a shared shortcut is ambiguous in Qt and fires neither)."""

from dataclasses import fields

from PyQt5.QtWidgets import QAction, QMenu

from labelimg_rel.gui.actions import Actions


def _menu_actions(menu: QMenu) -> set[QAction]:
    found = set()
    for act in menu.actions():
        found.add(act)
        if act.menu() is not None:
            found |= _menu_actions(act.menu())
    return found


def test_every_command_is_in_a_named_menu(make_window):
    window = make_window()
    acts = window.acts
    assert set(acts.menus) == {"file", "edit", "view", "help"}
    in_menus = set().union(*(_menu_actions(m) for m in acts.menus.values()))
    commands = [getattr(acts, f.name) for f in fields(Actions)
                if isinstance(getattr(acts, f.name), QAction)]
    assert len(commands) >= 34  # the camera, calibration and carry-forward toggles included
    missing = [c.text() for c in commands if c not in in_menus]
    assert missing == []
    assert acts.menu("file").title() == "&File" and acts.camera in _menu_actions(acts.menu("file"))


def test_no_two_commands_share_a_key(make_window):
    window = make_window()
    seen: dict[str, str] = {}
    for act in window.findChildren(QAction):
        for key in act.shortcuts():
            text = key.toString()
            assert text not in seen, f"{text}: {seen.get(text)} and {act.text()}"
            seen[text] = act.text()
    assert seen["G"] == "&Suggest Relations" and seen["Ctrl+M"] == "Relation &Matrix"

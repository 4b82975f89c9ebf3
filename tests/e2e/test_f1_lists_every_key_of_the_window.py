"""F1 (Help → Keyboard Shortcuts) lists every key of the window: each menu action's keys as they
are bound (read from the menus when it opens, so a feature's own keys such as Ctrl+H are there),
then the canvas gestures. A newcomer had only the README's table, outside the window."""

from gui_helpers import key
from PyQt5.QtCore import Qt
from PyQt5.QtGui import QKeySequence
from PyQt5.QtTest import QTest

from labelimg_rel.gui.shortcuts_help import ShortcutsDialog


def _bound(window) -> dict[str, str]:
    out = {}
    for menu in window.acts.menus.values():
        for act in menu.actions():
            if act.shortcuts():
                out[act.shortcuts()[0].toString(QKeySequence.NativeText)] = act.text()
    return out


def test_f1_lists_every_key_of_the_window(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    key(window, Qt.Key_F1)
    help_ = window.acts.help
    qtbot.waitUntil(lambda: help_.dialog is not None and help_.dialog.isVisible())
    dialog = help_.dialog
    assert isinstance(dialog, ShortcutsDialog) and dialog.windowTitle() == "Keyboard Shortcuts"
    shown = {keys.split(" / ")[0]: text for keys, text in dialog.rows()}
    bound = _bound(window)
    assert len(bound) >= 25
    for keys, text in bound.items():
        assert keys in shown, (keys, text)
        assert text.replace("&", "").rstrip("…") in shown[keys]
    for keys in ("W", "D", "A", "Space", "Ctrl+S", "Ctrl+H", "Ctrl+M", "G", "R", "N", "F1"):
        assert keys in shown, keys
    assert "Right-drag box to box" in shown and "1-9" in shown and "Esc" in shown
    key(window, Qt.Key_F1)  # again: the one dialog comes to the front, no second one
    assert help_.dialog is dialog
    QTest.keyClick(dialog, Qt.Key_Escape)  # Esc closes it, as any dialog
    qtbot.waitUntil(lambda: help_.dialog is None)
    key(window, Qt.Key_D)  # the canvas has the keys again
    qtbot.waitUntil(lambda: window.current == window.dataset.images[1])

"""Each toolbar button's tooltip names its command and key as the menu reads, without the
menu's trailing ellipsis ("Open Dir… (Ctrl+U)" read like a cut-off text)."""

from PyQt5.QtGui import QKeySequence


def test_toolbar_tooltips_name_the_command_and_its_key(make_window):
    window = make_window()
    toolbar = window.acts.toolbar
    shown = [a for a in toolbar.actions() if not a.isSeparator()]
    assert len(shown) >= 10
    for act in shown:
        tip, keys = act.toolTip(), act.shortcut().toString(QKeySequence.PortableText)
        assert "…" not in tip, tip
        assert tip.startswith(act.text().replace("&", "").rstrip("…")), tip
        if keys:
            assert tip.endswith(f"({keys})"), tip

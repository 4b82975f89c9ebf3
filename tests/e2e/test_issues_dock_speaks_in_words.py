"""The Issues dock names each issue's kind in words ("Inverse conflict: ..."), not as the code
``check --json`` prints ("inverse_conflict: ..."), which read like an error of the program;
the code stays in the row's tooltip for whoever scripts against it."""

from gui_helpers import key
from PyQt5.QtCore import Qt


def test_issues_dock_speaks_in_words(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    key(window, Qt.Key_N)  # the demo's deliberately mislabelled frame
    panel = window.issues_panel
    rows = [panel.list.item(i) for i in range(panel.list.count())]
    assert rows
    texts = [row.text() for row in rows]
    assert any(t.startswith("⚠ Inverse conflict: ") for t in texts), texts
    assert not any("_" in t.split(":")[0] for t in texts), texts
    for row, issue in zip(rows, panel.issues, strict=True):
        assert row.data(Qt.UserRole) == issue.kind
        assert f"'{issue.kind}'" in row.toolTip()

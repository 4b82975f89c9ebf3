"""Opening a menu and moving over its items keeps the status bar's message: Qt sends an empty
status tip per hovered item, and the window cleared the message with it (a save's "not kept:"
note was gone as soon as the user opened File to look). A status tip that says something still
shows."""

from PyQt5.QtCore import QPoint
from PyQt5.QtTest import QTest


def test_browsing_a_menu_keeps_the_status_message(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    message = "Saved; not kept in a.xml: 1 box had fractional coordinates"
    window.statusBar().showMessage(message)
    menu = window.acts.menu("file")
    bar = window.menuBar()
    menu.popup(bar.mapToGlobal(QPoint(0, bar.height())))
    qtbot.waitUntil(menu.isVisible)
    for act in menu.actions()[:6]:  # hover down the menu, as a user looking for a command
        if not act.isSeparator():
            QTest.mouseMove(menu, menu.actionGeometry(act).center())
            QTest.qWait(20)
    assert menu.activeAction() is not None  # the hover reached the items
    assert window.statusBar().currentMessage() == message
    menu.close()
    tipped = menu.actions()[0]
    tipped.setStatusTip("Open a folder of images")
    tipped.showStatusText(bar)  # a real tip is shown, as before
    assert window.statusBar().currentMessage() == "Open a folder of images"

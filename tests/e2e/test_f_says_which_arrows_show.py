"""F says in the status bar which arrows the canvas shows now: with no box selected nothing
changed on screen, and F looked dead."""

from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel.gui.actions import FOCUS_OFF, FOCUS_ON


def test_f_says_which_arrows_show(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    key(window, Qt.Key_F)
    assert window.scene.focus_only and window.acts.focus.isChecked()
    assert window.statusBar().currentMessage() == FOCUS_ON
    key(window, Qt.Key_F)
    assert not window.scene.focus_only
    assert window.statusBar().currentMessage() == FOCUS_OFF

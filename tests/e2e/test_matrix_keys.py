"""The canvas keys that make sense in the matrix work there too: with the keyboard in the matrix
(Ctrl+M), Enter accepts the pending suggestions, Esc discards them, G suggests, D/A step, Space
verifies and N goes to the next image with issues, as on the canvas."""

from gui_helpers import key
from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication

from labelimg_rel.demo import MISLABELLED_FRAME

BOXES_ONLY_FRAME = 2  # demo frame: four boxes, no relations


def _matrix(window):
    window.acts.matrix.trigger()  # Ctrl+M: the keyboard goes to the matrix
    panel = window.matrix_panel
    assert QApplication.focusWidget() is panel.view
    return panel


def mkey(window, panel, k, modifiers=Qt.NoModifier) -> None:
    key(window, k, modifiers, widget=panel.view)
    assert QApplication.focusWidget() is panel.view  # the keys stay in the matrix


def test_enter_in_the_matrix_accepts_the_pending_suggestions(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[BOXES_ONLY_FRAME])
    panel = _matrix(window)
    mkey(window, panel, Qt.Key_G)
    assert len(window.suggestions) == 12 and window.doc.ann.relations == {}
    mkey(window, panel, Qt.Key_Return)
    assert len(window.doc.ann.relations) == 12 and not window.suggestions
    assert window.doc.undo_stack.count() == 1  # one step, as on the canvas
    assert "Accepted 12" in window.statusBar().currentMessage()


def test_esc_in_the_matrix_discards_the_pending_suggestions(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[BOXES_ONLY_FRAME])
    panel = _matrix(window)
    mkey(window, panel, Qt.Key_G)
    assert len(window.suggestions) == 12
    mkey(window, panel, Qt.Key_Escape)
    assert not window.suggestions and window.doc.ann.relations == {}
    assert window.statusBar().currentMessage() == "Suggestions discarded"
    # Enter with nothing pending changes nothing (the status bar says so).
    mkey(window, panel, Qt.Key_Enter)
    assert window.doc.ann.relations == {} and window.doc.undo_stack.count() == 0


def test_d_a_space_and_n_work_from_the_matrix(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    images = window.dataset.images
    panel = _matrix(window)
    mkey(window, panel, Qt.Key_D)
    assert window.current == images[1]
    mkey(window, panel, Qt.Key_D)
    assert window.current == images[2]
    mkey(window, panel, Qt.Key_A)
    assert window.current == images[1]
    verified = window.doc.ann.verified
    mkey(window, panel, Qt.Key_Space)
    assert window.doc.ann.verified is not verified
    mkey(window, panel, Qt.Key_Space)
    assert window.doc.ann.verified is verified
    window.open_image(images[MISLABELLED_FRAME + 1])
    panel.view.setFocus()
    mkey(window, panel, Qt.Key_N)  # wraps round to the planted wrong relation's frame
    assert window.current == images[MISLABELLED_FRAME]

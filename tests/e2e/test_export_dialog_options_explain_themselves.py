"""File → Export Visual Genome…: every option says what it does (a tooltip, as its
command-line twin's --help line), and the h5 test split is offered only with the h5 it splits
(it took input with the h5 off, to no effect)."""

from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QAbstractButton, QApplication, QWidget

from labelimg_rel.gui.export_dialog import ExportDialog


def test_export_dialog_options_explain_themselves(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    seen: dict[str, object] = {}

    def look() -> None:
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, ExportDialog):
            QTimer.singleShot(10, look)
            return
        options: list[QWidget] = [dlg.out, dlg.only_verified, dlg.include_unlabelled, dlg.sgg,
                                  dlg.test_fraction]
        seen["untold"] = [w.objectName() or type(w).__name__ for w in options
                          if not w.toolTip().strip()]
        seen["split_before"] = dlg.test_fraction.isEnabled()
        if dlg.sgg.isEnabled():  # h5py installed: tick the h5 as a user does
            box: QAbstractButton = dlg.sgg
            QTest.mouseClick(box, Qt.LeftButton, pos=box.rect().bottomLeft() / 2)
            seen["split_with_h5"] = dlg.test_fraction.isEnabled()
            QTest.mouseClick(box, Qt.LeftButton, pos=box.rect().bottomLeft() / 2)
            seen["split_after"] = dlg.test_fraction.isEnabled()
        dlg.reject()

    QTimer.singleShot(0, look)
    window.acts.export.trigger()
    assert seen["untold"] == []
    assert seen["split_before"] is False
    if "split_with_h5" in seen:
        assert seen["split_with_h5"] is True and seen["split_after"] is False

"""File → Export Visual Genome… showed the output folder in a ~140 px field: of
'/home/someone/.../vg_export' only the tail was readable. The field is now wide enough for
the whole path, and the dialog still fits a 1366x768 screen."""

from PyQt5.QtCore import QTimer
from PyQt5.QtWidgets import QApplication

from labelimg_rel.gui.export_dialog import PATH_FIELD_MAX_PX, ExportDialog


def test_the_export_dialog_shows_the_whole_output_path(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    seen: dict[str, int] = {}

    def look() -> None:
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, ExportDialog):
            QTimer.singleShot(10, look)
            return
        field = dlg.out
        seen["need"] = field.fontMetrics().horizontalAdvance(field.text())
        seen["field"] = field.width()
        seen["dialog"] = dlg.width()
        dlg.reject()

    QTimer.singleShot(0, look)
    window.acts.export.trigger()
    assert len(window.session.export_dir()) > 40  # a real path, as a user's
    # Whole up to what fits the screen (a CI's tmp path can be longer than that).
    assert seen["field"] >= min(seen["need"] + 8, PATH_FIELD_MAX_PX)
    assert seen["dialog"] <= 1366

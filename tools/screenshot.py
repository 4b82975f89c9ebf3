"""The README screenshot, taken from the real window on the demo data.

python tools/screenshot.py resources/screenshot.png
"""

from __future__ import annotations

import os
import sys
import tempfile

from PyQt5.QtCore import QSettings
from PyQt5.QtWidgets import QApplication


def main(out: str) -> None:
    tmp = tempfile.mkdtemp()
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, tmp)
    app = QApplication(sys.argv[:1])
    from labelimg_rel.demo import write_demo
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    paths = write_demo(os.path.join(tmp, "demo"), n=12)
    window = MainWindow(load_label_set())
    window.resize(1500, 900)
    window.show()
    window.open_dir(paths["images"], paths["labels"])
    window.load_poses(paths["poses"])
    window.files_panel.model.finish_scan()
    window.loader.settle()
    app.processEvents()
    window.view.fit_window()
    window.relations_panel.table.selectRow(5)
    app.processEvents()
    window.grab().save(out)
    window.close()
    window.deleteLater()
    app.processEvents()


if __name__ == "__main__":
    main(sys.argv[1])

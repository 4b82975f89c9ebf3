"""`labelimg-rel IMAGES --predictions FILE` opens the window with the predictions in the dock;
a missing file is refused before any window opens (one line, exit 2)."""

from __future__ import annotations

import json

from conftest import make_image

from labelimg_rel.cli import main


def test_missing_predictions_file_is_refused_before_the_window(tmp_path, capsys):
    make_image(tmp_path / "images" / "a.jpg")
    assert main([str(tmp_path / "images"), "--predictions", str(tmp_path / "nope.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nope.json" in err[0] and "no such file" in err[0]


def test_predictions_option_loads_them_into_the_dock(tmp_path, isolated_settings, qtbot):
    from labelimg_rel.gui.app import create_window

    make_image(tmp_path / "images" / "a.jpg", (640, 480))
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"format": "labelimg-rel-predictions", "version": 1, "images": [
        {"file": "a.jpg", "boxes": [{"label": "cup", "box": [10, 10, 100, 100], "score": 0.9}],
         "relations": []}]}))
    window = create_window(str(tmp_path / "images"), predictions=str(path))
    qtbot.addWidget(window)
    try:
        assert window.predictions.preds is not None and len(window.predictions.preds) == 1
        assert [i.index for i in window.predictions.items] == [0]  # the cup is pending
        assert "unknown labels kept: cup" in window.predictions.source.text()
    finally:
        window.doc.mark_saved()
        window.close()
        window.loader.shutdown()

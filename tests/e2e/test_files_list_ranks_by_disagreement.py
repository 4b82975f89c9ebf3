"""With a model's predictions loaded, the Files list's Order box ranks frames by how much model
and labels disagree (most first, unranked frames after them in folder order, each ranked row
naming its count); D steps in that order and N steps down the ranking; back to folder order, N
is next-with-issues again. Without predictions (or after another folder opens) the box is off."""

from __future__ import annotations

import json

from conftest import make_image
from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation

PREDICATES = ["left of", "right of", "above", "below"]
RED, ROBOT, YELLOW = (40, 300, 160, 400), (300, 60, 560, 420), (60, 40, 150, 120)


def labelled(folder, name, missing: bool, wrong: bool):
    make_image(folder / name, (640, 480))
    ann = ImageAnnotation(filename=name, width=640, height=480)
    ann.add_box("red container", RED)  # 1
    ann.add_box("robot manipulator", ROBOT)  # 2
    ann.add_box("yellow container", YELLOW)  # 3
    ann.add_relation(1, "left of", 2)
    if not missing:
        ann.add_relation(2, "right of", 1)
    ann.add_relation(3, "below" if wrong else "above", 1)
    write_voc(ann, str(folder / (name[:-4] + ".xml")))


def predictions(tmp_path, names):
    def vec(p, s):
        return [s if q == p else round((1 - s) / 3, 3) for q in PREDICATES]

    doc = {"format": "labelimg-rel-predictions", "version": 1, "predicates": PREDICATES,
           "images": [{"file": n,
                       "boxes": [{"label": "red container", "box": list(RED), "score": 0.95},
                                 {"label": "robot manipulator", "box": list(ROBOT), "score": 0.9},
                                 {"label": "yellow container", "box": list(YELLOW),
                                  "score": 0.9}],
                       "relations": [{"subject": 0, "object": 1, "scores": vec("left of", .8)},
                                     {"subject": 1, "object": 0, "scores": vec("right of", .7)},
                                     {"subject": 2, "object": 0, "scores": vec("above", .9)}]}
                      for n in names]}
    path = tmp_path / "preds.json"
    path.write_text(json.dumps(doc))
    return str(path)


def shown_rows(window):
    fp = window.files_panel
    return [fp.proxy.data(fp.proxy.index(r, 0)) for r in range(fp.proxy.rowCount())]


def test_files_list_ranks_frames_by_disagreement_and_n_steps_down_it(make_window, tmp_path):
    folder = tmp_path / "images"
    labelled(folder, "a.jpg", missing=True, wrong=False)  # one disagreement
    labelled(folder, "b.jpg", missing=True, wrong=True)  # the most
    labelled(folder, "c.jpg", missing=False, wrong=False)  # model and labels agree
    make_image(folder / "d.jpg", (640, 480))  # not labelled, not predicted
    window = make_window(folder)
    files, panel = window.files_panel, window.predictions
    order = files.order
    assert window.current == "a.jpg"
    assert not order.isEnabled()  # no predictions: nothing to rank by
    assert order.toolTip() and "disagree" in order.toolTip()
    assert panel.load(predictions(tmp_path, ["a.jpg", "b.jpg", "c.jpg"]))
    assert order.isEnabled() and files.visible_names() == ["a.jpg", "b.jpg", "c.jpg", "d.jpg"]

    key(window, Qt.Key_Down, widget=order)  # "Most disagreement first"
    assert order.currentIndex() == 1 and window.frame_ranking.active
    assert files.visible_names() == ["b.jpg", "a.jpg", "c.jpg", "d.jpg"]
    counts = window.frame_ranking.counts
    assert counts["b.jpg"] > counts["a.jpg"] > counts["c.jpg"] == 0
    rows = shown_rows(window)  # the count first, where a narrow list still shows it
    assert rows[0].startswith(f"◆ {counts['b.jpg']}  b.jpg")
    assert rows[1].startswith("◆ 1  a.jpg") and rows[2].startswith("◆ 0  c.jpg")
    assert rows[3].startswith("d.jpg")
    fp = window.files_panel
    tip = fp.proxy.data(fp.proxy.index(1, 0), Qt.ToolTipRole)
    assert "1 disagreement with the loaded predictions" in tip
    assert panel.n_follows.isChecked()  # the dock shows the same one choice

    key(window, Qt.Key_N)  # from a.jpg, the last frame that disagrees: around to the top
    assert window.current == "b.jpg"
    key(window, Qt.Key_D)  # D follows the list's order
    assert window.current == "a.jpg"
    key(window, Qt.Key_N)
    assert window.current == "b.jpg"
    key(window, Qt.Key_N)
    assert window.current == "a.jpg"

    key(window, Qt.Key_Up, widget=order)  # back to folder order
    assert not window.frame_ranking.active and not panel.n_follows.isChecked()
    assert files.visible_names() == ["a.jpg", "b.jpg", "c.jpg", "d.jpg"]
    key(window, Qt.Key_N)  # next-with-issues again: none here, so N stays
    assert window.current == "a.jpg"

    panel.n_follows.click()  # the dock's checkbox turns the same ranking on
    assert order.currentIndex() == 1 and files.visible_names()[0] == "b.jpg"

    other = tmp_path / "other"
    make_image(other / "x.jpg", (640, 480))
    window.open_dir(str(other))
    assert not order.isEnabled() and order.currentIndex() == 0
    assert not window.frame_ranking.active and files.visible_names() == ["x.jpg"]

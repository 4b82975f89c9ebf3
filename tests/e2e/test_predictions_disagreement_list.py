"""On a labelled frame the Predictions dock lists where model and labels disagree: a planted
missing relation and a planted wrong one are named, clicking a row selects what it names on
the canvas, the missing triple is shown as a suggestion (a click accepts it), and N visits
frames by disagreement."""

from __future__ import annotations

import json

from conftest import make_image
from gui_helpers import key
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation

PREDICATES = ["left of", "right of", "above", "below"]
RED, ROBOT, YELLOW = (40, 300, 160, 400), (300, 60, 560, 420), (60, 40, 150, 120)


def labelled(folder, name, wrong=True):
    make_image(folder / name, (640, 480))
    ann = ImageAnnotation(filename=name, width=640, height=480)
    ann.add_box("red container", RED)  # 1
    ann.add_box("robot manipulator", ROBOT)  # 2
    ann.add_box("yellow container", YELLOW)  # 3
    ann.add_relation(1, "left of", 2)
    # planted: 'robot right of red' is missing; 'yellow below red' is wrong (it is above)
    ann.add_relation(3, "below" if wrong else "above", 1)
    write_voc(ann, str(folder / (name[:-4] + ".xml")))


def predictions(tmp_path, names):
    def vec(p, s):
        return [s if q == p else round((1 - s) / 3, 3) for q in PREDICATES]

    doc = {"format": "labelimg-rel-predictions", "version": 1, "predicates": PREDICATES,
           "images": [{"file": n,
                       "boxes": [{"label": "red container", "box": [42, 298, 161, 402],
                                  "score": 0.95},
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


def test_disagreements_name_the_planted_errors_and_select_them(make_window, tmp_path):
    folder = tmp_path / "images"
    labelled(folder, "a.jpg")
    window = make_window(folder)
    panel = window.predictions
    assert panel.load(predictions(tmp_path, ["a.jpg"]))
    texts = [panel.list.item(i).text() for i in range(panel.list.count())]
    missing = [t for t in texts if "missing label: robot manipulator #2 right of red" in t]
    wrong = [t for t in texts if "label error: yellow container #3 below red container #1" in t]
    assert missing and wrong, texts
    assert "it says 'above'" in wrong[0]
    assert not any("left of" in t for t in texts)  # model and labels agree there
    # a click on the wrong one selects that relation on the canvas
    row = texts.index(wrong[0])
    rect = panel.list.visualItemRect(panel.list.item(row))
    QTest.mouseClick(panel.list.viewport(), Qt.LeftButton, Qt.NoModifier, rect.center())
    assert window.scene.selected_relation_ids() == [2]
    # the missing one selects its two boxes, and is shown as a suggestion to accept
    row = texts.index(missing[0])
    rect = panel.list.visualItemRect(panel.list.item(row))
    QTest.mouseClick(panel.list.viewport(), Qt.LeftButton, Qt.NoModifier, rect.center())
    assert sorted(window.scene.selected_box_ids()) == [1, 2]
    assert window.suggestions.predicate(2, 1) == "right of"
    assert (2, 1) in window.scene.pending_items
    key(window, Qt.Key_Return)  # accepts the shown suggestions (nothing is pending as boxes)
    assert window.doc.ann.find_relation(2, "right of", 1) is not None
    texts = [panel.list.item(i).text() for i in range(panel.list.count())]
    assert not any("missing label: robot manipulator #2 right of" in t for t in texts)


def test_n_follows_the_disagreement_ranking(make_window, tmp_path):
    folder = tmp_path / "images"
    labelled(folder, "a.jpg", wrong=False)  # only the missing relation
    labelled(folder, "b.jpg", wrong=True)  # missing and wrong (and the wrong one's twin)
    labelled(folder, "c.jpg", wrong=False)
    window = make_window(folder)
    panel = window.predictions
    panel.load(predictions(tmp_path, ["a.jpg", "b.jpg"]))
    panel.rank_button.click()
    assert [n for n, _c in panel.ranking.order] == ["b.jpg", "a.jpg"]
    assert "R@50" in panel.ranking.summary.text()
    panel.n_follows.setChecked(True)
    key(window, Qt.Key_N)  # from a.jpg, the last of the list: around to the top
    assert window.current == "b.jpg"
    key(window, Qt.Key_N)
    assert window.current == "a.jpg"
    panel.n_follows.setChecked(False)
    key(window, Qt.Key_N)  # off: N is next-with-issues again (none here)
    assert window.current == "a.jpg"

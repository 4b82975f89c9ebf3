"""The Statistics view's dashed 50 % / 90 % cover lines are labelled so they cannot be read as a
predicate: "50 % above" beside the bar of the predicate "above" read as one."""

from __future__ import annotations

from PIL import Image
from PyQt5.QtGui import QPainter

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.panels import stats_dialog
from labelimg_rel.model import ImageAnnotation


def _folder(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    for i in range(3):
        name = f"{1650000000000000000 + i}.png"
        Image.new("RGB", (64, 48)).save(folder / name)
        ann = ImageAnnotation(filename=name, width=64, height=48)
        ann.add_box("cup", (1, 1, 10, 10))
        ann.add_box("bowl", (1, 30, 10, 40))
        ann.add_box("robot manipulator", (40, 1, 60, 40))
        ann.add_relation(1, "above", 2)
        ann.add_relation(1, "above", 3)
        ann.add_relation(2, "below", 1)
        ann.add_relation(3, "right of", 1)
        write_voc(ann, folder / name.replace(".png", ".xml"))
    return folder


def test_cover_lines_are_not_labelled_like_a_predicate(make_window, tmp_path, qtbot,
                                                       monkeypatch):
    painted: list[str] = []

    class Recording(QPainter):
        """The real painter, keeping every text it draws."""

        def drawText(self, *args):  # noqa: N802 - Qt's name
            painted.append(str(args[-1]))
            return super().drawText(*args)

    monkeypatch.setattr(stats_dialog, "QPainter", Recording)
    window = make_window(_folder(tmp_path))
    window.acts.stats.trigger()
    dlg = window.stats_dialog
    qtbot.waitUntil(lambda: dlg.reading is None and dlg.stats is not None, timeout=20000)
    chart = next(c for c in dlg.charts if c.section.key == "predicates")
    assert chart.section.marks  # 'above' is half the relations: a 50 % line after its bar
    painted.clear()
    chart.grab()
    tags = [t for t in painted if "%" in t]
    assert tags, painted
    predicates = {"above", "below", "left", "right"}
    for tag in tags:
        assert not predicates & set(tag.lower().split()), tag
        assert "of relations" in tag

"""D reviews the new image once: the arrows' warning colours in its first frame and the docks
that follow it (Issues, matrix, file counts) share one review; an edit reviews again."""

from conftest import make_image
from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel import review as review_module
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui import main_window
from labelimg_rel.model import ImageAnnotation


def frames(folder, n: int = 3) -> None:
    """Frames with two boxes and one relation whose predicate is not predefined (an issue)."""
    for i in range(n):
        name = f"frame_{i:02d}.png"
        make_image(folder / name, (480, 320), (80 + 20 * i, 110, 140))
        ann = ImageAnnotation(filename=name, width=480, height=320)
        a = ann.add_box("red container", (40, 200, 140, 280))
        b = ann.add_box("orange container", (200, 210, 300, 290))
        ann.add_relation(a.id, "left of", b.id)
        ann.add_relation(a.id, f"zork {i}", b.id)
        write_voc(ann, folder / f"frame_{i:02d}.xml")


def test_the_review_runs_once_per_switch(make_window, tmp_path, qtbot, monkeypatch):
    frames(tmp_path / "img")
    window = make_window(tmp_path / "img")
    window.loader.settle()
    qtbot.wait(300)  # the first image's docks have followed
    runs: list[str] = []
    real = review_module.review

    def counted(ann, *args, **kwargs):
        runs.append(ann.filename)
        return real(ann, *args, **kwargs)

    for module in (review_module, main_window):  # wherever the window looks it up
        if hasattr(module, "review"):
            monkeypatch.setattr(module, "review", counted)
    key(window, Qt.Key_D)
    odd = next(r.id for r in window.doc.ann.relations.values() if r.predicate.startswith("zork"))
    assert window.scene.arrows[odd].in_issue  # coloured before the first frame
    qtbot.waitUntil(lambda: [i.kind for i in window.issues_panel.issues]
                    == ["unknown_predicate"], timeout=10_000)
    qtbot.wait(300)  # everything the switch leaves for later is done
    assert window.issues_panel.issues[0].relation_ids == [odd]
    assert runs == ["frame_01.png"]
    # An edit is reviewed afresh: the kept result of the switch is not reused for it.
    window.scene.select_only(relation_ids=[odd])
    key(window, Qt.Key_Delete)
    assert odd not in window.doc.ann.relations
    assert window.issues_panel.issues == [] and runs == ["frame_01.png"] * 2
    window.doc.undo_stack.undo()
    assert [i.kind for i in window.issues_panel.issues] == ["unknown_predicate"]
    assert window.scene.arrows[odd].in_issue and len(runs) == 3

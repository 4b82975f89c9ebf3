"""D re-points the canvas items at the next frame's boxes and relations instead of making new
ones (a third of a step's GUI time went to making, adding and removing them), and nothing of
the frame before shows: no old box, tag, arrow or plate, no old selection or pick."""

from conftest import make_image
from gui_helpers import click_box, key
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.canvas.arrows import RelationItem
from labelimg_rel.gui.canvas.items import BoxItem, LabelTag
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.spatial import all_pair_relations

BOXES = [("red container", (40, 200, 140, 280)), ("orange container", (200, 210, 300, 290)),
         ("yellow container", (360, 200, 460, 280)), ("robot manipulator", (220, 20, 420, 90))]


def frames(folder, counts: list[int]) -> None:
    """One frame per entry of ``counts``, with that many boxes (shifted per frame, labels in a
    different order) and all their pairwise relations."""
    for i, n in enumerate(counts):
        name = f"frame_{i:02d}.png"
        make_image(folder / name, (480, 320), (80 + 20 * i, 110, 140))
        ann = ImageAnnotation(filename=name, width=480, height=320)
        for label, (x1, y1, x2, y2) in (BOXES[i % 2:] + BOXES[:i % 2])[:n]:
            ann.add_box(label, (x1 + 3 * i, y1, x2 + 3 * i, y2))
        for s, p, o in all_pair_relations(list(ann.boxes.values())):
            ann.add_relation(s, p, o)
        write_voc(ann, folder / f"frame_{i:02d}.xml")


def shown_items(window) -> tuple[list[BoxItem], list[LabelTag], list[RelationItem]]:
    items = [i for i in window.scene.items() if i.isVisible()]
    return ([i for i in items if isinstance(i, BoxItem)],
            [i for i in items if isinstance(i, LabelTag)],
            [i for i in items if isinstance(i, RelationItem)])


def assert_shows_only_this_frame(window) -> None:
    ann, scene = window.doc.ann, window.scene
    boxes, tags, arrows = shown_items(window)
    assert sorted(b.box_id for b in boxes) == sorted(ann.boxes)
    assert all(scene.boxes[b.box_id] is b for b in boxes)
    assert sorted(t.text() for t in tags) == sorted(
        f"{b.label} #{bid}" for bid, b in ann.boxes.items())
    for b in boxes:  # each box where this frame has it, its tag beside it
        x1, y1, x2, y2 = ann.boxes[b.box_id].rect
        assert b.model_rect_now() == (x1, y1, x2, y2)
        assert not b.isSelected() and b.role == ""
    assert sorted(a.relation_id for a in arrows) == sorted(ann.relations)
    for a in arrows:
        rel = ann.relations[a.relation_id]
        assert a.pair == (rel.subject_id, rel.object_id) and not a.isSelected()
        assert a.tag.text() == rel.predicate
    assert scene.selectedItems() == [] and scene.picks == []
    assert sorted(window.scene.layout_report.plate_rects) == sorted(ann.relations)


def test_stepping_between_frames_reuses_the_canvas_items(make_window, tmp_path):
    frames(tmp_path / "img", [4, 4, 4])
    window = make_window(tmp_path / "img")
    window.loader.settle()
    before = {id(i) for i in [*window.scene.boxes.values(), *window.scene.arrows.values()]}
    assert len(before) == 4 + 12
    key(window, Qt.Key_D)
    after = {id(i) for i in [*window.scene.boxes.values(), *window.scene.arrows.values()]}
    assert after == before  # the same items, re-pointed at the next frame
    window.scene.ensure_layout()
    assert_shows_only_this_frame(window)


def test_stepping_to_a_smaller_frame_and_back_shows_nothing_stale(make_window, tmp_path,
                                                                   qtbot):
    frames(tmp_path / "img", [4, 2, 0, 3, 4])
    window = make_window(tmp_path / "img")
    window.loader.settle()
    click_box(window, 1)  # a pick and a selection on the frame being left
    click_box(window, 2)
    assert window.scene.picks == [1, 2]
    for _ in range(4):
        key(window, Qt.Key_D)
        qtbot.wait(10)
        window.scene.ensure_layout()
        assert_shows_only_this_frame(window)
        # the hidden surplus is not hit either: a click where a box of the old frame was
        hits = window.scene.items(window.scene.sceneRect().center())
        assert all(h.isVisible() for h in hits)
    for _ in range(4):
        key(window, Qt.Key_A)
        window.scene.ensure_layout()
        assert_shows_only_this_frame(window)

"""Space means one thing, stated in the key table: it asks the carried-boxes model whether an
offer is pending. Pending, Space accepts exactly that offer (verified) and steps on; nothing
pending, Space toggles verified. The canvas draws whatever the model holds, and Esc drops it."""

from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.gui_helpers import key

T0, PERIOD = 1_650_000_000_000_000_000, 200_000_000
OFFER = [("cup", (10, 10, 40, 40)), ("bowl", (60, 10, 100, 40))]


def _folder(tmp_path, n: int = 3):
    folder = tmp_path / "seq"
    for i in range(n):
        make_image(folder / f"{T0 + i * PERIOD}.png", (160, 90))
    return folder


def test_space_accepts_what_the_carried_model_holds_and_steps_on(make_window, tmp_path):
    window = make_window(_folder(tmp_path))
    first = window.current
    window.carried.set_offer("elsewhere.png", OFFER, [1, 2], [(1, "left of", 2)])
    assert len(window.carry.preview.box_rects()) == 2  # the canvas follows the model
    key(window, Qt.Key_Space)
    assert window.current != first
    assert window.carried.offer.source == first  # the accepted boxes are offered on again
    key(window, Qt.Key_Escape)
    window.open_image(first)
    ann = window.doc.ann
    assert [(b.label, b.rect) for b in ann.boxes.values()] == OFFER and ann.verified
    assert [(r.subject_id, r.predicate, r.object_id) for r in ann.relations.values()] == \
        [(1, "left of", 2)]


def test_space_with_nothing_carried_toggles_verified_and_stays(make_window, tmp_path):
    folder = _folder(tmp_path)
    ann = ImageAnnotation(filename=f"{T0}.png", width=160, height=90)
    ann.add_box("cup", (10, 10, 40, 40))
    write_voc(ann, folder / f"{T0}.xml")
    window = make_window(folder)
    name = window.current
    assert not window.carried.pending and not window.doc.ann.verified
    key(window, Qt.Key_Space)
    assert window.current == name and window.doc.ann.verified
    key(window, Qt.Key_Space)
    assert not window.doc.ann.verified


def test_esc_drops_the_carried_offer_from_model_and_canvas(make_window, tmp_path):
    window = make_window(_folder(tmp_path))
    window.carried.set_offer("elsewhere.png", OFFER, [1, 2], [])
    key(window, Qt.Key_Escape)
    assert not window.carried.pending and window.carry.preview.box_rects() == []
    assert not window.doc.ann.boxes
    assert window.statusBar().currentMessage() == "Carried boxes discarded"

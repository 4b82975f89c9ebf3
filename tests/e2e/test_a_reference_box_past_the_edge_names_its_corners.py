"""A reference-tool JSON whose box reaches past the image said only "annotation 2 ('bowl')
lies outside the 64x48 image": nothing told the user which numbers to fix. The reason (window
read-only note) now gives the box's corners, as the VOC reader's does; the file is untouched."""

import json

from conftest import make_image
from fuzz_corpus import ref_json


def test_a_reference_box_past_the_edge_names_its_corners(make_window, tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "x.png", (64, 48))
    doc = ref_json()
    doc[0]["annotations"][1]["coordinates"] = {"x": 60, "y": 25, "width": 20, "height": 20}
    (folder / "x.json").write_text(json.dumps(doc))
    before = (folder / "x.json").read_bytes()
    window = make_window(folder)
    window.open_image("x.png")
    assert window.doc.read_only
    assert window.doc.read_only_reason.endswith(
        "annotation 2 ('bowl') lies outside the 64x48 image: (50,15)-(70,35)")
    assert (folder / "x.json").read_bytes() == before

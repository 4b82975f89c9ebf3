"""The file list's full review, run in a worker process for big folders, reads the files the
window reads: in a reference-format folder with both ``f.xml`` and ``f.json`` it counts the
JSON's boxes, as opening the image does (the worker used to read the XML)."""

from __future__ import annotations

import json

from conftest import make_image

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.panels import files_panel
from labelimg_rel.gui.settings import Preferences
from labelimg_rel.model import ImageAnnotation


def test_the_worker_review_counts_the_reference_json_in_a_reference_folder(
        make_window, tmp_path, monkeypatch):
    folder = tmp_path / "img"
    for i in range(3):
        name = f"f{i}.png"
        make_image(folder / name, (120, 80))
        ann = ImageAnnotation(filename=name, width=120, height=80)
        ann.add_box("red container", (5, 5, 40, 40))
        write_voc(ann, folder / f"f{i}.xml")
        (folder / f"f{i}.json").write_text(json.dumps([{"image": name, "annotations": [
            {"label": "red container", "coordinates": {"x": 20, "y": 20, "width": 30,
                                                       "height": 30}},
            {"label": "orange container", "coordinates": {"x": 80, "y": 40, "width": 30,
                                                          "height": 30}}], "predicates": []}]))
    Preferences().remember_folder(str(folder), save_format="reference")
    monkeypatch.setattr(files_panel, "PROCESS_THRESHOLD", 1)  # review in a worker process
    window = make_window(folder)
    assert window.dataset.save_format == "reference"
    assert len(window.doc.ann.boxes) == 2  # the image opened from its JSON
    infos = window.files_panel.model.infos
    assert [infos[f"f{i}.png"].boxes for i in range(3)] == [2, 2, 2]

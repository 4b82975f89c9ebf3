"""One reader for every export size: the worker processes of a big export get the folder's save
format, so a reference-format folder with both ``a.xml`` and ``a.json`` exports the same bytes
through the workers as in this process (the workers used to read the XML)."""

from __future__ import annotations

import json
import os

from conftest import make_image

from labelimg_rel import export
from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set


def _folder(tmp_path):
    images = tmp_path / "img"
    for i in range(6):
        name = f"f{i}.png"
        make_image(images / name, (120, 80))
        ann = ImageAnnotation(filename=name, width=120, height=80)
        ann.add_box("red container", (5, 5, 40, 40))
        write_voc(ann, images / f"f{i}.xml")  # one box in every XML
        (images / f"f{i}.json").write_text(json.dumps([{"image": name, "annotations": [
            {"label": "red container", "coordinates": {"x": 20, "y": 20, "width": 30,
                                                       "height": 30}},
            {"label": "orange container", "coordinates": {"x": 80, "y": 40, "width": 30,
                                                          "height": 30}}],
            "predicates": [{"ID": "1", "subject_label": "red container",
                            "object_label": "orange container", "predicate": "left of"}]}]))
    return images


def _files(out) -> dict[str, bytes]:
    return {n: (out / n).read_bytes() for n in sorted(os.listdir(out))}


def test_worker_processes_read_the_reference_json_as_this_process_does(tmp_path, monkeypatch):
    images = _folder(tmp_path)
    labels = load_label_set()
    here = tmp_path / "here"
    export.export_vg(Dataset(images, save_format="reference"), str(here), labels)
    objects = json.loads((here / "objects.json").read_text())
    assert [len(o["objects"]) for o in objects] == [2] * 6  # the JSON, the folder's format

    monkeypatch.setattr(export, "PARALLEL_MIN", 1)
    monkeypatch.setattr(export, "PARALLEL_CHUNK", 2)

    def no_fallback(*_args):  # the workers must do the reading, not a silent fallback
        raise AssertionError("the worker processes were not used")

    monkeypatch.setattr(export, "_load_sequential", no_fallback)
    workers = tmp_path / "workers"
    export.export_vg(Dataset(images, save_format="reference"), str(workers), labels)
    here_files, worker_files = _files(here), _files(workers)
    here_files.pop(export.MANIFEST_NAME), worker_files.pop(export.MANIFEST_NAME)
    assert worker_files == here_files

"""Image listing, annotation lookup order and per-file status."""

import json
import os

from labelimg_rel.dataset import Dataset, Status, list_images
from labelimg_rel.formats.reference import write_reference
from labelimg_rel.formats.voc import write_voc
from tests.conftest import make_image


def test_images_are_listed_naturally_and_case_insensitively(tmp_path):
    for name in ("img10.JPG", "img2.png", "img1.jpeg", "a.BMP", "b.tif", "c.TIFF", "notes.txt",
                 "x.xml", ".hidden.jpg"):
        (tmp_path / name).write_bytes(b"")
    os.mkdir(tmp_path / "dir.jpg")
    assert list_images(tmp_path) == ["a.BMP", "b.tif", "c.TIFF", "img1.jpeg", "img2.png",
                                     "img10.JPG"]


def test_status_covers_none_labelled_verified_unreadable(tmp_path, two_cups):
    for name in ("a.jpg", "b.jpg", "c.jpg", "d.jpg"):
        make_image(tmp_path / "img" / name)
    save = tmp_path / "ann"
    write_voc(two_cups, save / "a.xml")
    two_cups.verified = True
    write_voc(two_cups, save / "b.xml")
    (save / "c.xml").write_text("<annotation><size>")
    ds = Dataset(tmp_path / "img", save)
    infos = [ds.info(n) for n in ds.images]
    assert [i.status for i in infos] == [Status.ANNOTATED, Status.VERIFIED, Status.UNREADABLE,
                                         Status.NONE]
    assert (infos[0].boxes, infos[0].relations) == (3, 2)
    assert "well-formed" in infos[2].error


def test_our_voc_in_save_dir_shadows_reference_json_beside_the_image(tmp_path, two_cups):
    make_image(tmp_path / "img" / "a.jpg")
    write_reference([two_cups], tmp_path / "img" / "a.json")
    ds = Dataset(tmp_path / "img", tmp_path / "ann")
    ann, path = ds.load("a.jpg")
    assert path == str(tmp_path / "img" / "a.json") and len(ann.relations) == 2
    ann.remove_box(1)
    saved = ds.save("a.jpg", ann)
    assert saved == str(tmp_path / "ann" / "a.xml")
    assert ds.load("a.jpg")[1] == saved and len(ds.load("a.jpg")[0].boxes) == 2
    # The original reference file is never modified.
    assert len(json.loads((tmp_path / "img" / "a.json").read_text())[0]["annotations"]) == 3


def test_new_annotation_reads_the_size_from_the_image(tmp_path):
    make_image(tmp_path / "a.png", (123, 45))
    ann = Dataset(tmp_path).new_annotation("a.png")
    assert (ann.width, ann.height, ann.filename) == (123, 45, "a.png")


def test_quick_status_then_full_reading(tmp_path, two_cups):
    make_image(tmp_path / "a.jpg")
    write_voc(two_cups, tmp_path / "a.xml")
    text = (tmp_path / "a.xml").read_text().replace("<object_id>2</object_id>",
                                                    "<object_id>9</object_id>", 1)
    (tmp_path / "a.xml").write_text(text)  # relation 1 now names a missing box
    ds = Dataset(tmp_path)
    quick = ds.quick_info("a.jpg")
    assert quick.status == Status.ANNOTATED and (quick.boxes, quick.relations) == (3, 2)
    full = ds.info("a.jpg")
    assert full.status == Status.UNREADABLE and "missing box id 9" in full.error

"""In a folder saved in the reference format, the image's ``<stem>.json`` may be labelme's: a
save must not replace it with a reference list (its polygons would be gone). It is refused in
one line naming the file, which is left as it was; a VOC save writes the .xml beside it."""

import json

import pytest
from conftest import make_image

from labelimg_rel.dataset import Dataset
from labelimg_rel.errors import RefusedError
from tests.unit.test_labelme_files_read import SHAPES, labelme_doc


def test_reference_save_refuses_to_replace_a_labelme_file(tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "a.png", (64, 48))
    theirs = json.dumps(labelme_doc(SHAPES)).encode()
    (folder / "a.json").write_bytes(theirs)
    ds = Dataset(folder, save_format="reference")
    ann, _path = ds.load("a.png")
    ann.add_box("bowl", (1, 1, 9, 9))
    with pytest.raises(RefusedError, match="not a reference JSON") as exc:
        ds.save("a.png", ann)
    assert "a.json" in str(exc.value) and "\n" not in str(exc.value)
    assert (folder / "a.json").read_bytes() == theirs
    voc = Dataset(folder)
    voc.load("a.png")
    voc.save("a.png", ann)
    assert (folder / "a.json").read_bytes() == theirs and (folder / "a.xml").exists()

"""Dataset.parse_ahead: the window's next open of an image takes a parse made ahead (off its
GUI thread) only while the file holds the same bytes; other readers neither take nor spoil it."""

from PIL import Image

from labelimg_rel import dataset_listing
from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import to_voc_bytes
from labelimg_rel.model import ImageAnnotation


def folder(tmp_path, label: str = "red container") -> Dataset:
    Image.new("RGB", (64, 48)).save(tmp_path / "a.png")
    write(tmp_path, label)
    return Dataset(str(tmp_path))


def write(tmp_path, label: str) -> None:
    ann = ImageAnnotation(filename="a.png", width=64, height=48)
    ann.add_box(label, (1, 1, 30, 30))
    (tmp_path / "a.xml").write_bytes(to_voc_bytes(ann))


def counting(monkeypatch) -> list[str]:
    calls: list[str] = []
    real = dataset_listing.parse_annotation_bytes

    def spy(data, path, dirs, name, *args, **kwargs):
        calls.append(name)
        return real(data, path, dirs, name, *args, **kwargs)

    monkeypatch.setattr(dataset_listing, "parse_annotation_bytes", spy)
    return calls


def test_the_opening_read_takes_the_parse_made_ahead(tmp_path, monkeypatch):
    ds = folder(tmp_path)
    calls = counting(monkeypatch)
    ds.parse_ahead("a.png")
    assert ds.info("a.png").boxes == 1  # the file list's scan parses for itself ...
    ann, _path = ds.load("a.png")  # ... and leaves the parse ahead to the window's open
    assert [b.label for b in ann.boxes.values()] == ["red container"]
    assert calls == ["a.png", "a.png"]  # parse_ahead and the scan; not the open
    assert ds.stamps["a.png"] is not None  # the save target's stamp is kept as before


def test_a_file_changed_after_the_parse_ahead_is_read_anew(tmp_path, monkeypatch):
    ds = folder(tmp_path)
    ds.parse_ahead("a.png")
    write(tmp_path, "blue bowl")  # another tool rewrites it
    ann, _path = ds.load("a.png")
    assert [b.label for b in ann.boxes.values()] == ["blue bowl"]

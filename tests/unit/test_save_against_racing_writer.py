"""The window's save (``Dataset.save``) against another writer of ours rewriting the file every
few milliseconds: no save ever replaces a version it did not load. Checked by content: the
racer writes numbered versions, each save names the version it edited, and the history shows
what every save replaced."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

from conftest import make_image

from labelimg_rel.dataset import Dataset
from labelimg_rel.errors import ConflictError
from labelimg_rel.history import read_version, versions

CYCLES = 120

RACER = textwrap.dedent("""
    import sys, time
    from labelimg_rel.locked_write import UNCHECKED, replace_annotation
    from labelimg_rel.model import ImageAnnotation
    from labelimg_rel.formats.voc import to_voc_bytes
    path, stop = sys.argv[1], sys.argv[2]
    import os
    n = 0
    while not os.path.exists(stop):
        n += 1
        ann = ImageAnnotation(filename="a.png", width=64, height=48, folder=f"racer v{n}")
        ann.add_box("cup", (1, 1, 10, 10))
        replace_annotation(path, to_voc_bytes(ann), UNCHECKED, "import")
        time.sleep(0.003)
    print(n)
""")


def test_no_save_replaces_a_version_it_did_not_load(tmp_path, monkeypatch):
    monkeypatch.setenv("LABELIMG_REL_HISTORY_VERSIONS", "100000")
    folder = tmp_path / "shared"
    make_image(folder / "a.png", (64, 48))
    target = folder / "a.xml"
    stop = tmp_path / "stop"
    env = dict(os.environ, LABELIMG_REL_HISTORY_VERSIONS="100000")
    racer = subprocess.Popen([sys.executable, "-c", RACER, str(target), str(stop)], env=env,
                             stdout=subprocess.PIPE, text=True)
    dataset = Dataset(folder)
    saved: list[str] = []  # the version each successful save edited
    conflicts = 0
    try:
        while not target.exists():
            pass
        for cycle in range(CYCLES):
            ann, _ = dataset.load("a.png")
            assert ann is not None
            base = ann.folder
            ann.folder = f"window {cycle} edited {base}"
            try:
                dataset.save("a.png", ann)
            except ConflictError:
                conflicts += 1
                continue
            saved.append(base)
    finally:
        stop.touch()
        rounds = int(racer.communicate(timeout=60)[0])
    assert rounds > 10 and saved
    kept = versions(str(target))[::-1]  # oldest first
    by_index = {v.index: v for v in kept}
    checked = 0
    for v in kept:
        if v.writer != "window":
            continue
        text = read_version(str(target), v.index).decode()
        edited = text.split("edited ", 1)[1].split("</folder>", 1)[0]
        before = by_index[v.index - 1]  # what this save replaced, kept just before it
        replaced = read_version(str(target), before.index).decode()
        assert f"<folder>{edited}</folder>" in replaced, (v, before)
        checked += 1
    assert checked == len(saved)

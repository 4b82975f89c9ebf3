"""Issue 22, items 4 and 14: labels of megabytes. ``stats --plot`` draws them cut short (Pillow
raised ValueError on text over 1 M characters); ``suggest --write`` refuses in one line to
write a VOC file the tool itself could not read back (libxml2 refuses a text node over 10 MB),
which would also have hidden the reference JSON beside it."""

from __future__ import annotations

import pytest
from fuzz_corpus import TEN_MB_LABEL, long_label_folder, tree_digest
from fuzz_runner import cli_env, problems, run_cli

from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def test_stats_plot_draws_megabyte_labels_cut_short(tmp_path):
    folder = long_label_folder(tmp_path)
    plot = tmp_path / "stats.png"
    res = run_cli("stats-plot", ["stats", folder, "--plot", plot], cli_env(tmp_path), timeout=60)
    assert not problems(res), problems(res)
    assert res.code in (0, 1) and plot.stat().st_size > 1000


def test_suggest_write_refuses_a_voc_file_its_reader_would_refuse(tmp_path):
    folder = long_label_folder(tmp_path)
    before = tree_digest(folder)
    res = run_cli("suggest", ["suggest", folder, "--write"], cli_env(tmp_path), timeout=60)
    assert not problems(res), problems(res)
    assert res.code == 1
    refused = [ln for ln in res.stdout.splitlines() if "a.xml" in ln]
    assert len(refused) == 1 and "longer than the 10 MB an XML reader accepts" in refused[0]
    after = tree_digest(folder)
    assert not (folder / "a.xml").exists()
    assert after["a.json"] == before["a.json"]


def test_write_voc_refuses_a_text_over_the_reader_limit(tmp_path):
    ann = ImageAnnotation(filename="a.png", width=64, height=48)
    ann.add_box(TEN_MB_LABEL, (1, 1, 10, 10))
    with pytest.raises(AnnotationFileError, match="label of box #1 is 10 MiB"):
        write_voc(ann, tmp_path / "a.xml")
    assert not (tmp_path / "a.xml").exists()

"""Issue 22's cyclic VG ids family: relationships in a cycle and onto themselves, an object id
in two images, an image listed twice. ``import vg`` finishes in one pass (exit 1, each dropped
relationship listed), and what it wrote reads back and exports again."""

from __future__ import annotations

from fuzz_corpus import cyclic_vg_folder, png_bytes, tree_digest
from fuzz_runner import cli_env, problems, run_cli

from labelimg_rel.dataset import load_annotation


def test_import_of_cyclic_and_repeated_vg_ids_finishes_and_round_trips(tmp_path):
    vg = cyclic_vg_folder(tmp_path)
    before = tree_digest(vg)
    out = tmp_path / "labels"
    res = run_cli("import", ["import", "vg", vg, "-o", out], cli_env(tmp_path), timeout=20)
    assert not problems(res), problems(res)
    assert res.code == 1
    assert "cannot be related to itself" in res.stdout and "a second image" in res.stdout
    c1 = load_annotation(str(out / "c1.xml"), [])
    assert sorted((r.subject_id, r.object_id) for r in c1.relations.values()) == [
        (1, 2), (2, 3), (3, 1)]  # the cycle is kept, the self-loops dropped
    for name in ("c1.png", "c2.png"):
        (out / name).write_bytes(png_bytes())
    again = run_cli("export", ["export", "vg", out, "-o", tmp_path / "vg2"], cli_env(tmp_path))
    assert not problems(again), problems(again)
    assert again.code == 0
    assert tree_digest(vg) == before

"""Every ``# type: ignore`` in the package names the error it silences (a bare one hides any
new error on its line), and the ones that silenced nothing are gone (camera.py, cli/coco.py)."""

from __future__ import annotations

import re

from test_lint import ROOT, _run

BARE = re.compile(r"#\s*type:\s*ignore(?!\[)")


def test_no_type_ignore_is_bare():
    bare = [f"{path.relative_to(ROOT)}:{n}"
            for path in sorted((ROOT / "labelimg_rel").rglob("*.py"))
            for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
            if BARE.search(line)]
    assert bare == []


def test_the_camera_and_coco_modules_need_every_ignore_they_have(tmp_path):
    result = _run("mypy", "--ignore-missing-imports", "--follow-imports=silent",
                  "--warn-unused-ignores", "--enable-error-code", "ignore-without-code",
                  "--cache-dir", str(tmp_path / "cache"),
                  "labelimg_rel/camera.py", "labelimg_rel/cli/coco.py")
    assert result.returncode == 0, result.stdout + result.stderr

"""formats/ holds readers and writers: its modules build the core's data types (the model, the
pose track) and use its file services, but reach no domain module (camera model, sync, export,
dataset), so a format can be read without the machinery that uses it."""

import ast
from pathlib import Path

import labelimg_rel
from labelimg_rel import pose_track
from labelimg_rel.formats import poses

PKG = Path(labelimg_rel.__file__).resolve().parent
# What a format module may import from the core: errors, atomic writes, the size limits of
# files, the data types it builds, image sizes, and the label resolution the reference reader
# applies.
ALLOWED = {"errors", "atomic", "limits", "model", "images", "pose_track", "label_resolution"}


def core_imports(path: Path) -> set[str]:
    """The core modules (labelimg_rel.X) a formats/ module imports, type-hint imports included."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level == 2:  # from ..x import y
                out.add(node.module.split(".")[0] if node.module else
                        next(a.name for a in node.names))
            elif node.level == 0 and node.module and node.module.startswith("labelimg_rel."):
                part = node.module.split(".")[1]
                if part != "formats":
                    out.add(part)
        elif isinstance(node, ast.Import):
            out.update(a.name.split(".")[1] for a in node.names
                       if a.name.startswith("labelimg_rel.") and
                       a.name.split(".")[1] != "formats")
    return out


def test_format_modules_import_no_domain_module():
    bad = {p.name: sorted(core_imports(p) - ALLOWED) for p in (PKG / "formats").glob("*.py")}
    assert not {k: v for k, v in bad.items() if v}


def test_the_camera_file_reader_knows_no_camera_model():
    assert core_imports(PKG / "formats" / "camera_file.py") <= {"errors", "atomic", "limits"}


def test_pose_track_is_a_core_type_still_named_by_the_reader():
    assert poses.PoseTrack is pose_track.PoseTrack
    assert pose_track.PoseTrack.__module__ == "labelimg_rel.pose_track"


def test_the_pose_table_helpers_are_private_to_formats():
    """Pose tables have one entry point (formats.poses.load_poses); the readers behind it are
    used by nothing outside formats/."""
    for path in PKG.rglob("*.py"):
        if "formats" in path.relative_to(PKG).parts:
            continue
        text = path.read_text(encoding="utf-8")
        assert "formats._pose" not in text and "formats._stamp" not in text, path
    assert {p.name for p in (PKG / "formats").glob("pose*.py")} == {"poses.py",
                                                                    "pose_sources.py"}

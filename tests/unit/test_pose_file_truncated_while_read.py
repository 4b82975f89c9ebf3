"""A pose file another program truncates while the fast reader reads it gives a clean result
or a one-line error, never a dead process: the fast readers read the file, they do not
memory-map it (a mapped page past the new end raises SIGBUS, which Python cannot catch)."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest
from fuzz_runner import cli_env

from labelimg_rel.formats import _pose_arrow

# argv: pose file. The fast path is taken for any size; the file is cut to a third of its
# size just as pyarrow's CSV reader starts on it (after the reader got hold of the file).
READER = textwrap.dedent("""
    import os, sys
    import pyarrow.csv
    from labelimg_rel.errors import AnnotationFileError
    from labelimg_rel.formats import _pose_fast
    from labelimg_rel.formats.poses import load_poses
    path = sys.argv[1]
    _pose_fast.MIN_BYTES = 0
    real_open = pyarrow.csv.open_csv
    def cut_then_open(*args, **kwargs):
        os.truncate(path, os.path.getsize(path) // 3)
        return real_open(*args, **kwargs)
    pyarrow.csv.open_csv = cut_then_open
    try:
        track = load_poses(path)
    except AnnotationFileError as exc:
        print("refused:", exc)
    else:
        print("read", len(track))
    """)


@pytest.mark.skipif(not _pose_arrow.available(), reason="pyarrow is in the [fast] extra")
def test_a_pose_file_truncated_while_read_does_not_kill_the_process(tmp_path):
    path = tmp_path / "poses.csv"
    rows = 60_000  # about 2.5 MB: many pages past the cut
    path.write_text("timestamp,x,y,z\n" + "".join(
        f"{1650000000000000000 + k * 10_000_000},{k * 1e-4:.6f},0.25,0.5\n"
        for k in range(rows)))
    proc = subprocess.run([sys.executable, "-c", READER, str(path)], env=cli_env(tmp_path),
                          capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, (proc.returncode, proc.stderr[-2000:])
    out = proc.stdout.strip()
    assert out.startswith(("read ", "refused: ")), out
    if out.startswith("read "):
        assert 0 < int(out.split()[1]) <= rows // 3 + 1  # only what was there when read

"""The fast readers (pyarrow's CSV reader, pandas' C parser) each give exactly what the streaming
reader gives, on every file: the same stamps (exact int64), the same bits of every coordinate,
the same report and frame id, or the same refusal. Common layouts take the fast path (pyarrow
first); anything irregular falls back, and so does every file when neither library is
installed."""

import random
import subprocess
import sys

import numpy as np
import pytest

from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats import _pose_fast, _pose_pandas, poses
from labelimg_rel.formats.poses import load_poses
from tests.fuzz_corpus import pose_family
from tests.unit.test_pose_loading import layouts

T0 = 1_650_000_000_123_456_789
ROSTOPIC = ("%time,field.header.seq,field.header.stamp,field.header.frame_id,"
            "field.pose.position.x,field.pose.position.y,field.pose.position.z,"
            "field.pose.orientation.x,field.pose.orientation.y,field.pose.orientation.z,"
            "field.pose.orientation.w\n")


BACKENDS = ["_pose_arrow", "_pose_pandas"]


@pytest.fixture(autouse=True)
def fast_for_every_size(monkeypatch):
    """The fast readers take small files too here (they leave files under 16 MB to the
    streaming reader, which is quicker than importing a library for them)."""
    monkeypatch.setattr(_pose_fast, "MIN_BYTES", 0)


@pytest.fixture(params=BACKENDS)
def backend(request, monkeypatch):
    """Each fast reader alone (skipped where its library is missing)."""
    pytest.importorskip({"_pose_arrow": "pyarrow.csv", "_pose_pandas": "pandas"}[request.param])
    monkeypatch.setattr(_pose_fast, "BACKENDS", (request.param,))
    return request.param


def outcome(path, monkeypatch, fast: bool, **kw):
    """What load_poses gives with or without the fast path (a refusal is its message)."""
    with monkeypatch.context() as m:
        if not fast:
            m.setattr(poses, "_load_fast", lambda *a: None)
        try:
            t = load_poses(path, **kw)
        except AnnotationFileError as exc:
            return ("refused", str(exc))
    r = t.report
    return (t.stamps_ns.dtype, t.stamps_ns.tolist(), t.xyz.view(np.int64).tolist(), t.layout,
            t.stamp_source, t.frame_id, r.rows, r.skipped, r.first_skipped_lines,
            r.duplicates, r.unsorted)


def rostopic(rng: random.Random, rows: int) -> str:
    out = [ROSTOPIC]
    for k in range(rows):
        s = T0 + k * 10_000_000 + rng.randint(-3, 3) * 1_000_000
        x, y, z = (rng.uniform(-2, 2) for _ in range(3))
        out.append(f"{s + 1_500_000},{k},{s},base_link,{x!r},{y:.6f},{z:g},0.0,0.0,0.0,1.0\n")
    return "".join(out)


def tum(rng: random.Random, rows: int, sep: str = " ") -> str:
    out = ["# timestamp tx ty tz qx qy qz qw\n"]
    for k in range(rows):
        ns = T0 + k * 33_333_333
        frac = f"{ns % 10**9:09d}"[:rng.choice([9, 9, 6, 3, 1])]
        out.append(sep.join([f"{ns // 10**9}.{frac}", repr(rng.uniform(-1, 1)), "0.25",
                             f"{-k * 1e-7!r}", "0", "0", "0", "1"]) + "\n")
    return "".join(out)


def variants() -> dict[str, str]:
    rng = random.Random(7)
    good = rostopic(rng, 300)
    lines = good.splitlines(keepends=True)
    t = tum(rng, 200)
    out = {f"layout_{k}": v for k, v in layouts().items()}
    out.update({
        "rostopic": good, "rostopic_no_final_newline": good.rstrip("\n"),
        "rostopic_unsorted_dups": lines[0] + "".join(lines[1:][::-1]) + lines[5] + lines[9],
        "rostopic_bad_row": "".join(lines[:50]) + "1,2,3\n" + "".join(lines[50:]),
        "rostopic_nan": "".join(lines[:20]) + lines[20].replace(",0.0,0.0,0.0,1.0", ",nan") +
                        "".join(lines[21:]),
        "rostopic_nan_xyz": "".join(lines[:3]) + lines[3].replace("base_link,", "base_link,nan,", 1)
                            + "".join(lines[4:]),
        "rostopic_blank_line": "".join(lines[:10]) + "\n" + "".join(lines[10:]),
        "rostopic_comment": "".join(lines[:10]) + "# paused\n" + "".join(lines[10:]),
        "rostopic_quoted": "".join(lines[:10]) + lines[10].replace("base_link", '"base,link"')
                           + "".join(lines[11:]),
        "rostopic_crlf": good.replace("\n", "\r\n"),
        "rostopic_empty_frame": good.replace("base_link", ""),
        "rostopic_late_frame": "".join(lines[:5]).replace("base_link", "") + "".join(lines[5:]),
        "rostopic_long_rows": good.replace(",1.0\n", ",1.0,extra\n"),
        "rostopic_ragged": "".join(lines[:30]) + lines[30].replace(",1.0\n", ",1.0,x\n") +
                           "".join(lines[31:]),
        "rostopic_big_stamp": "".join(lines[:4]) + lines[4].replace(str(T0 + 40_000_000)[:4],
                                                                    "9923", 1)
                              + "".join(lines[5:]),
        "rostopic_sci": good.replace(",0.0,0.0,0.0,1.0", ",1e-05,0,0,1"),
        "rostopic_spaces": good.replace(",", ", "),
        "rostopic_underscore": good.replace("0.0,0.0,0.0", "0_0,0.0,0.0"),
        "rostopic_signs": good.replace(",0.0,0.0,0.0,1.0", ",+0.0,-0.0,0.0,1.0"),
        "rostopic_frac_stamp": good.replace(f",{T0},", f",{T0}.5,", 1),
        "rostopic_nonascii": good.replace("base_link", "base_\u00e9", 3),
        "rostopic_ctrl": good.replace("base_link", "base\x0blink", 1),
        "tum": t, "tum_tabs": tum(rng, 50, "\t"), "tum_double_space": t.replace(" 0 ", "  0 "),
        "tum_trailing_space": t.replace("\n", " \n"), "tum_headerless": t.split("\n", 1)[1],
        "tum_signed": t.replace("\n1650", "\n-1650", 3), "tum_plus": t.replace("\n1650", "\n+1650"),
        "tum_no_fraction": "".join(f"{1650000000 + k} 1.5 2 3 0 0 0 1\n" for k in range(20)),
        "tum_long_fraction": t.replace(" ", "123456 ", 1),
        "tum_bad_fraction": t.replace(".", ".-", 2),
        "tum_dot_only": t.replace(t.splitlines()[3].split()[0], ".", 1),
        "plain_ms": "timestamp,x,y,z\n" + "".join(f"{T0 // 10**6 + k},{k}.5,-1,2\n"
                                                   for k in range(40)),
        "plain_semicolon": "timestamp;x;y;z\n" + "".join(f"{T0 + k};{k}.5;-1;2\n"
                                                         for k in range(40)),
        "ros2_secs_nsecs": "header.stamp.sec,header.stamp.nanosec,pose.position.x,"
                           "pose.position.y,pose.position.z\n" + "".join(
                               f"{1650000000 + k},{k * 1000},1,2,3\n" for k in range(40)),
        "ros2_overflow": "header.stamp.sec,header.stamp.nanosec,pose.position.x,"
                         "pose.position.y,pose.position.z\n9223372036,999999999,1,2,3\n"
                         "1650000000,5,1,2,3\n",
        "bom": "\ufeff" + good,
        "iso_index": ",x,y,z\n2022-04-15 05:20:00.125429241,1,2,3\n"
                     "2022-04-15 05:20:00.225429241,1,2,4\n",
    })
    return out


@pytest.mark.parametrize("name", sorted(variants()))
def test_fast_path_equals_streaming_reader(tmp_path, monkeypatch, name, backend):
    path = tmp_path / f"{name}.csv"
    path.write_bytes(variants()[name].encode("utf-8"))
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)
    assert outcome(path, monkeypatch, True, stamp="record") == \
        outcome(path, monkeypatch, False, stamp="record")


@pytest.mark.parametrize("name", sorted(pose_family(random.Random(0))))
def test_fast_path_equals_streaming_reader_on_the_fuzz_corpus(tmp_path, monkeypatch, name,
                                                              backend):
    data = pose_family(random.Random(0))[name]
    path = tmp_path / f"{name}.csv"
    path.write_bytes(data)
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)


@pytest.mark.parametrize("name", ["rostopic", "tum", "tum_headerless", "plain_ms",
                                  "ros2_secs_nsecs", "layout_rostopic-odometry", "layout_euroc",
                                  "rostopic_spaces", "rostopic_sci"])
def test_common_layouts_take_the_fast_path(tmp_path, monkeypatch, name, backend):
    path = tmp_path / "p.csv"
    path.write_text(variants()[name])
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
    assert len(load_poses(path)) > 0


def test_the_row_limit_is_kept_on_the_fast_path(tmp_path, monkeypatch, backend):
    rng = random.Random(3)
    path = tmp_path / "p.csv"
    path.write_text(rostopic(rng, 3000))
    fast, slow = outcome(path, monkeypatch, True), outcome(path, monkeypatch, False)
    assert fast == slow and fast[6] == 3000
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
    assert len(load_poses(path, max_rows=3000)) == 3000
    with pytest.raises(AnnotationFileError, match="more than 2,999 pose rows"):
        load_poses(path, max_rows=2999)


@pytest.mark.parametrize("name", ["rostopic", "tum", "rostopic_bad_row"])
def test_without_pandas_or_pyarrow_the_streaming_reader_reads_every_file(tmp_path, monkeypatch,
                                                                        name):
    path = tmp_path / "p.csv"
    path.write_text(variants()[name])
    with_libraries = outcome(path, monkeypatch, True)
    for module in ("pandas", "pyarrow", "pyarrow.csv"):
        monkeypatch.setitem(sys.modules, module, None)  # importing it now raises ImportError
    used = []
    real = poses._load_stream
    monkeypatch.setattr(poses, "_load_stream", lambda *a: used.append(1) or real(*a))
    assert outcome(path, monkeypatch, True) == with_libraries and used == [1]


@pytest.mark.parametrize("name", ["rostopic", "tum", "plain_ms", "ros2_secs_nsecs"])
def test_pyarrow_reads_first_and_pandas_without_it(tmp_path, monkeypatch, name):
    pytest.importorskip("pyarrow.csv")
    pytest.importorskip("pandas")
    from labelimg_rel.formats import _pose_arrow

    path = tmp_path / "p.csv"
    path.write_text(variants()[name])
    want = outcome(path, monkeypatch, False)
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
    calls: list[str] = []
    for module in (_pose_arrow, _pose_pandas):
        real = module.read
        monkeypatch.setattr(module, "read", lambda *a, real=real, module=module:
                            calls.append(module.__name__.rsplit(".", 1)[1]) or real(*a))
    assert outcome(path, monkeypatch, True) == want and calls == ["_pose_arrow"]
    monkeypatch.setitem(sys.modules, "pyarrow.csv", None)
    calls.clear()
    assert outcome(path, monkeypatch, True) == want and calls == ["_pose_pandas"]


def whitespace_oddities() -> dict[str, str]:
    """TUM-like tables whose gaps str.split() reads otherwise than a split at each space: the
    streaming reader's columns differ (or rows are short) where a naive split would shift."""
    rows = "".join(f"{1650000000 + k}.5 j{k} {k}.25 2 3\n" for k in range(3000))
    head = "# timestamp junk tx ty tz\n"  # the odd row, 2500, is past the first 64 KiB
    t = variants()["tum"]
    out = {"tabs": variants()["tum_tabs"], "leading_space": t.replace("\n1650", "\n 1650", 2),
           "double_space_in_used_cells": t.replace(" 0.25 ", "  0.25 ", 3),
           "gap_in_unread_column": head + rows.replace(" j2500 ", "  "),
           "comment_row": head + rows.replace("\n1650002500", "\n#1650002500")}
    for name, space in (("tab", "\t"), ("vt", "\x0b"), ("fs", "\x1c"), ("nbsp", "\u00a0"),
                        ("em_space", "\u2003"), ("ideographic_space", "\u3000")):
        out[f"{name}_in_unread_column"] = head + rows.replace(" j2500 ", f" j{space}2500 ")
    return out


@pytest.mark.parametrize("name", sorted(whitespace_oddities()))
def test_whitespace_tables_pyarrow_cannot_split_alike_it_leaves_to_pandas(tmp_path,
                                                                          monkeypatch, name):
    """pyarrow splits at each space; str.split() merges runs of whitespace. Where that differs
    in the cells up to the last one read, pyarrow declines and pandas (or the streaming reader)
    reads the file, giving the streaming reader's track. (Extra gaps after them change nothing
    read: tum_double_space and tum_trailing_space in the variants, read by pyarrow.)"""
    pytest.importorskip("pyarrow.csv")
    from labelimg_rel.formats import _pose_arrow

    path = tmp_path / f"{name}.txt"
    path.write_bytes(whitespace_oddities()[name].encode())
    want = outcome(path, monkeypatch, False)
    got: list[object] = []
    real = _pose_arrow.read
    monkeypatch.setattr(_pose_arrow, "read", lambda *a: got.append(real(*a)) or got[-1])
    assert outcome(path, monkeypatch, True) == want
    assert got in ([], [None]), "pyarrow read a table it splits otherwise"  # []: not asked


def test_a_nul_byte_past_the_first_block_goes_to_the_streaming_reader(tmp_path, monkeypatch):
    lines = rostopic(random.Random(5), 4000).splitlines(keepends=True)
    path = tmp_path / "p.csv"
    path.write_bytes("".join(lines[:3000]).encode() + lines[3000]
                     .replace("base_link,", "base_link,1\x00")
                     .encode() + "".join(lines[3001:]).encode())
    got = outcome(path, monkeypatch, True)
    assert got == outcome(path, monkeypatch, False)
    assert got[7] == 1 and got[8] == [3001]  # skipped, with its line number


def test_exact_stamps_beyond_float_precision(tmp_path):
    path = tmp_path / "traj.txt"
    path.write_text("# timestamp tx ty tz qx qy qz qw\n"
                    "1650000000.123456789 1 2 3 0 0 0 1\n1650000000.123456791 1 2 3 0 0 0 1\n")
    assert load_poses(path).stamps_ns.tolist() == [1650000000123456789, 1650000000123456791]


def test_a_small_file_is_read_without_importing_pandas_or_pyarrow(tmp_path, monkeypatch):
    pytest.importorskip("pandas")
    path = tmp_path / "p.csv"
    path.write_text(variants()["rostopic"])
    code = ("import sys; from labelimg_rel.formats.poses import load_poses; "
            f"t = load_poses({str(path)!r}); "
            "print(len(t), 'pandas' in sys.modules, 'pyarrow' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["300", "False", "False"]
    size = path.stat().st_size
    monkeypatch.setattr(_pose_fast, "MIN_BYTES", size + 1)
    used = []
    real = poses._load_stream
    monkeypatch.setattr(poses, "_load_stream", lambda *a: used.append(1) or real(*a))
    load_poses(path)
    assert used == [1]
    monkeypatch.setattr(_pose_fast, "MIN_BYTES", size)  # from that size on: a library
    load_poses(path)
    assert used == [1]


@pytest.mark.parametrize("name", ["rostopic", "rostopic_late_frame", "rostopic_empty_frame",
                                  "tum", "ros2_secs_nsecs", "rostopic_float_stamp_late"])
def test_chunked_reads_equal_the_streaming_reader(tmp_path, monkeypatch, name, backend):
    """Files read a chunk at a time give the same track; a chunk whose integer stamps pandas
    read through float64 (one stamp spelled '...0.0' there) or pyarrow refused as int64 is
    read again as text."""
    from labelimg_rel.formats import _pose_arrow

    monkeypatch.setattr(_pose_pandas, "CHUNK_ROWS", 64)
    monkeypatch.setattr(_pose_arrow, "BLOCK_BYTES", 4096)
    if name == "rostopic_float_stamp_late":
        lines = variants()["rostopic"].splitlines(keepends=True)
        stamp = lines[250].split(",")[2]
        text = "".join(lines[:250]) + lines[250].replace(f",{stamp},", f",{stamp}.0,") + \
            "".join(lines[251:])
    else:
        text = variants()[name]
    path = tmp_path / "p.csv"
    path.write_text(text)
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
    assert len(load_poses(path)) > 0


def test_evo_tum_stamps_are_read_from_pyarrow_buffers_not_row_by_row(tmp_path, monkeypatch):
    """evo writes every number of a TUM file with numpy.savetxt's '%.18e', stamps included:
    pyarrow reads it and the stamps' digits go from its buffers to the integer arithmetic, with
    no Python string a row (pandas made one a row: 0.28M rows/s against 0.5-1.1M before it)."""
    pytest.importorskip("pyarrow.csv")
    from labelimg_rel.formats import _pose_arrow, _stamp_digits

    stamps = 1_650_000_000.0031 + np.arange(5000) * 0.01
    rng = np.random.default_rng(4)
    path = tmp_path / "evo.tum"
    np.savetxt(path, np.column_stack((stamps, rng.normal(size=(5000, 7)))), delimiter=" ")
    want = outcome(path, monkeypatch, False)
    monkeypatch.setattr(_pose_pandas, "read", lambda *a: pytest.fail("pandas used"))
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
    per_row: list[int] = []
    real = _stamp_digits.matrix_stamps

    def counted(m, n, unit, convert, text_at):
        return real(m, n, unit, convert, lambda i: per_row.append(i) or text_at(i))
    monkeypatch.setattr(_pose_arrow, "matrix_stamps", counted)
    assert outcome(path, monkeypatch, True) == want
    assert per_row == []

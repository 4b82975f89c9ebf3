"""The pandas reader gives exactly what the streaming reader gives, on every file: the same
stamps (exact int64), the same bits of every coordinate, the same report and frame id, or the
same refusal. Common layouts take the fast path; anything irregular falls back, and so does
every file when pandas is not installed."""

import random
import subprocess
import sys

import numpy as np
import pytest

from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats import _pose_pandas, poses
from labelimg_rel.formats.poses import load_poses
from tests.fuzz_corpus import pose_family
from tests.unit.test_pose_loading import layouts

T0 = 1_650_000_000_123_456_789
ROSTOPIC = ("%time,field.header.seq,field.header.stamp,field.header.frame_id,"
            "field.pose.position.x,field.pose.position.y,field.pose.position.z,"
            "field.pose.orientation.x,field.pose.orientation.y,field.pose.orientation.z,"
            "field.pose.orientation.w\n")


@pytest.fixture(autouse=True)
def pandas_for_every_size(monkeypatch):
    """The fast reader takes small files too here (it leaves files under 16 MB to the streaming
    reader, which is quicker than importing pandas for them)."""
    monkeypatch.setattr(_pose_pandas, "MIN_BYTES", 0)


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
def test_fast_path_equals_streaming_reader(tmp_path, monkeypatch, name):
    path = tmp_path / f"{name}.csv"
    path.write_bytes(variants()[name].encode("utf-8"))
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)
    assert outcome(path, monkeypatch, True, stamp="record") == \
        outcome(path, monkeypatch, False, stamp="record")


@pytest.mark.parametrize("name", sorted(pose_family(random.Random(0))))
def test_fast_path_equals_streaming_reader_on_the_fuzz_corpus(tmp_path, monkeypatch, name):
    data = pose_family(random.Random(0))[name]
    path = tmp_path / f"{name}.csv"
    path.write_bytes(data)
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)


@pytest.mark.parametrize("name", ["rostopic", "tum", "tum_headerless", "plain_ms",
                                  "ros2_secs_nsecs", "layout_rostopic-odometry", "layout_euroc",
                                  "rostopic_spaces", "rostopic_sci"])
def test_common_layouts_take_the_fast_path(tmp_path, monkeypatch, name):
    pytest.importorskip("pandas")
    path = tmp_path / "p.csv"
    path.write_text(variants()[name])
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
    assert len(load_poses(path)) > 0


def test_the_row_limit_is_kept_on_the_fast_path(tmp_path, monkeypatch):
    pytest.importorskip("pandas")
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
def test_without_pandas_the_streaming_reader_reads_every_file(tmp_path, monkeypatch, name):
    path = tmp_path / "p.csv"
    path.write_text(variants()[name])
    with_pandas = outcome(path, monkeypatch, True)
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    used = []
    real = poses._load_stream
    monkeypatch.setattr(poses, "_load_stream", lambda *a: used.append(1) or real(*a))
    assert outcome(path, monkeypatch, True) == with_pandas and used == [1]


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


def test_a_small_file_is_read_without_importing_pandas(tmp_path, monkeypatch):
    pytest.importorskip("pandas")
    path = tmp_path / "p.csv"
    path.write_text(variants()["rostopic"])
    code = ("import sys; from labelimg_rel.formats.poses import load_poses; "
            f"t = load_poses({str(path)!r}); print(len(t), 'pandas' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["300", "False"]
    size = path.stat().st_size
    monkeypatch.setattr(_pose_pandas, "MIN_BYTES", size + 1)
    used = []
    real = poses._load_stream
    monkeypatch.setattr(poses, "_load_stream", lambda *a: used.append(1) or real(*a))
    load_poses(path)
    assert used == [1]
    monkeypatch.setattr(_pose_pandas, "MIN_BYTES", size)  # from that size on: pandas
    load_poses(path)
    assert used == [1]


@pytest.mark.parametrize("name", ["rostopic", "rostopic_late_frame", "rostopic_empty_frame",
                                  "tum", "ros2_secs_nsecs", "rostopic_float_stamp_late"])
def test_chunked_reads_equal_the_streaming_reader(tmp_path, monkeypatch, name):
    """Files read a chunk at a time give the same track; a chunk whose integer stamps pandas
    read through float64 (one stamp spelled '...0.0' there) is read again as text."""
    monkeypatch.setattr(_pose_pandas, "CHUNK_ROWS", 64)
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

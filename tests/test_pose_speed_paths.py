"""The word-arithmetic number reading of the pose fast path (pose_digits, pose_numbers),
checked value by value against Python itself: every coordinate bit for bit against float() of
its text, every stamp against the streaming reader's converter, on random values of every
shape, through the one-shape path (constant masks), the point search and the word-by-word path
(masks per row), and whole files against the streaming reader."""

import io
import math
import random
import re

import numpy as np
import pytest

from labelimg_rel.formats import pose_columns, pose_digits, poses
from labelimg_rel.formats.poses import load_poses
from tests.test_pose_fast_path import outcome

PATHS = ["one_shape", "any_shape", "word_by_word"]


def column(texts: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A block of one field a line, as read_columns hands it on: (block, starts, ends)."""
    data = pose_columns._FILLER + "".join(t + "\n" for t in texts).encode()
    arr = np.frombuffer(data, dtype=np.uint8)
    ends = np.flatnonzero(arr == 10)
    starts = np.concatenate(([pose_columns.PAD], ends[:-1] + 1))
    return arr, starts, ends


def _no_point_found(arr, s, e, length):
    """_read_pointed's answer when no field has its point among the first characters."""
    n = len(s)
    return (np.zeros(n, dtype=bool), np.zeros(n, dtype=np.uint64), np.zeros(n, dtype=np.int64),
            np.ones(n, dtype=bool))


@pytest.fixture(params=PATHS)
def path_kind(request, monkeypatch):
    """Run a test through each path: "any_shape" turns the one-shape path off (fields go
    through the point search, the rest word by word), "word_by_word" the point search too."""
    if request.param != "one_shape":
        monkeypatch.setattr(pose_digits, "_same_shape", lambda *a: None)
    if request.param == "word_by_word":
        monkeypatch.setattr(pose_digits, "_read_pointed", _no_point_found)
    return request.param


def random_float_texts(rng: random.Random, n: int) -> list[str]:
    out = []
    for _ in range(n):
        v = rng.choice([rng.uniform(-2, 2), rng.uniform(-1e6, 1e6), rng.random() * 1e-6,
                        rng.randint(-10**6, 10**6), rng.random()])
        style = rng.randrange(7)
        if style == 0:
            out.append(repr(float(v)))  # up to 17 digits: many beyond 2**53
        elif style == 1:
            out.append(f"{v:.{rng.randrange(0, 16)}f}")
        elif style == 2:
            out.append(f"{v:.{rng.randrange(1, 8)}g}")  # some in scientific notation
        elif style == 3:
            out.append(f"{rng.choice(['', '+', '-'])}{rng.randint(0, 10**8)}")
        elif style == 4:
            digits = "".join(rng.choice("0123456789") for _ in range(rng.randint(1, 22)))
            cut = rng.randint(0, len(digits))
            out.append(f"{rng.choice(['', '-'])}{digits[:cut]}.{digits[cut:]}")
        elif style == 5:
            out.append(rng.choice(["0", "-0", "0.0", "-0.0", ".5", "5.", "-.25", "+1.5",
                                   "00012.50", "0.30000000000000004", "9007199254740993",
                                   "1.7976931348623157", "123456789.123456789"]))
        else:
            out.append(f"{v:.6f}")
    return out


def bits(values) -> list[int]:
    return np.asarray(values, dtype=np.float64).view(np.int64).tolist()


def test_floats_are_float_of_the_text_bit_for_bit(path_kind):
    texts = random_float_texts(random.Random(1), 20_000)
    got = pose_columns.float_column(*column(texts))
    assert bits(got) == bits([float(t) for t in texts])


@pytest.mark.parametrize("fmt", ["{:.6f}", "{:.9f}", "{:.1f}", "{:.0f}", "{:.15f}", "{:.17f}",
                                 "{:.3f}", "{:+.4f}"])
def test_fixed_format_columns_are_exact(path_kind, fmt):
    """One shape a column (the one-shape path's case), signs mixed, some beyond 2**53."""
    rng = random.Random(fmt)
    texts = [fmt.format(rng.uniform(-9.9, 9.9)) for _ in range(5000)]
    got = pose_columns.float_column(*column(texts))
    assert bits(got) == bits([float(t) for t in texts])


def test_leading_spaces_and_signs_as_float_reads_them(path_kind):
    texts = [" 1.5", "  -2.25", "+3", "    4.0", " +0.5", "-7"]
    assert bits(pose_columns.float_column(*column(texts))) == bits([float(t) for t in texts])


@pytest.mark.parametrize("bad", ["1.2.3", "abc", "", "-", ".", "nan", "inf", "1e400", "--1",
                                 "1 2", "0x10"])
def test_a_field_float_refuses_or_not_finite_is_irregular(path_kind, bad):
    with pytest.raises(pose_columns.Irregular):
        pose_columns.float_column(*column(["1.5", bad, "2.5"]))


def test_texts_float_reads_but_no_plain_decimal_go_through_float(path_kind):
    texts = ["1e-05", "1_000.5", "2E3", " 7", "1.5"]
    assert bits(pose_columns.float_column(*column(texts))) == bits([float(t) for t in texts])


def random_stamp_texts(rng: random.Random, unit: str, n: int) -> list[str]:
    whole = {"s": 10, "ms": 13, "us": 16, "ns": 19}[unit]
    out = []
    for _ in range(n):
        w = str(rng.randint(10 ** (whole - 1), poses.INT64_MAX // poses.NS[unit] - 1))
        frac = "".join(rng.choice("0123456789") for _ in range(rng.choice([0, 1, 3, 6, 9, 12])))
        text = w if not frac and rng.random() < 0.5 else f"{w}.{frac}"
        out.append(rng.choice(["", "", "-", "+"]) + text)
    return out


@pytest.mark.parametrize("unit", ["s", "ms", "us", "ns"])
def test_stamps_equal_the_streaming_converter(path_kind, unit):
    """Exact int64 nanoseconds: 19 digits never pass through a float."""
    texts = random_stamp_texts(random.Random(unit), unit, 5000)
    convert = poses._converter(unit)
    got = pose_columns.stamp_column(*column(texts), unit, convert)
    assert got.dtype == np.int64 and got.tolist() == [convert(t) for t in texts]


@pytest.mark.parametrize("unit", ["s", "ns"])
def test_one_shape_stamp_columns(path_kind, unit):
    rng = random.Random(5)
    t0 = 1_650_000_000_123_456_789
    texts = [f"{(t0 + k * rng.randint(1, 10**7)) // 10**9}.{(t0 + k) % 10**9:09d}"
             if unit == "s" else str(t0 + k * 33_333_333) for k in range(3000)]
    convert = poses._converter(unit)
    assert pose_columns.stamp_column(*column(texts), unit, convert).tolist() == \
        [convert(t) for t in texts]


@pytest.mark.parametrize("text", ["9223372036854775807", "9223372036854775808",
                                  "-9223372036854775808", "9223372036.854775807",
                                  "9223372037.0", "18446744073709551616", "9" * 30, "1.5e9"])
def test_stamps_at_and_past_the_int64_edge(path_kind, text):
    unit = "s" if "." in text or "e" in text else "ns"
    convert = poses._converter(unit)
    try:
        want = convert(text)
    except ValueError:
        with pytest.raises(pose_columns.Irregular):
            pose_columns.stamp_column(*column([text, "1"]), unit, convert)
        return
    assert pose_columns.stamp_column(*column([text, "1"]), unit, convert).tolist() == \
        [want, convert("1")]


def random_rows_file(rng: random.Random, rows: int, tum: bool) -> str:
    texts = random_float_texts(rng, 3 * rows)
    t0 = 1_650_000_000_000_000_000
    if tum:
        lines = ["# timestamp tx ty tz qx qy qz qw\n"]
        for k in range(rows):
            ns = t0 + k * 10_000_000 + rng.randint(0, 999)
            lines.append(f"{ns // 10**9}.{ns % 10**9:09d} {texts[3 * k]} "
                         f"{texts[3 * k + 1]} {texts[3 * k + 2]} 0 0 0 1\n")
        return "".join(lines)
    lines = ["%time,field.header.seq,field.header.stamp,field.header.frame_id,"
             "field.pose.position.x,field.pose.position.y,field.pose.position.z\n"]
    for k in range(rows):
        ns = t0 + k * 10_000_000
        lines.append(f"{ns + 1500},{k},{ns},map,{texts[3 * k]},{texts[3 * k + 1]},"
                     f"{texts[3 * k + 2]}\n")
    return "".join(lines)


@pytest.mark.parametrize("tum", [False, True])
def test_random_files_equal_the_streaming_reader_and_stay_fast(tmp_path, monkeypatch,
                                                                path_kind, tum):
    path = tmp_path / "p.txt"
    path.write_text(random_rows_file(random.Random(int(tum)), 4000, tum))
    monkeypatch.setattr(pose_columns, "BLOCK", 20_000)  # many blocks
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
    assert len(load_poses(path)) == 4000


def test_whitespace_gap_column_left_empty_falls_back(tmp_path, monkeypatch):
    """str.split() merges two spaces: an empty unread column before a read one would shift the
    columns, so the streaming reader must read the file (its short row is a bad row)."""
    rows = "".join(f"{1650000000 + k}.5 j{k} {k} 2 3\n" for k in range(30))
    rows = rows.replace(" j7 ", "  ")
    path = tmp_path / "gap.txt"
    path.write_text("# timestamp junk tx ty tz\n" + rows)
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)
    assert load_poses(path).report.skipped == 1


@pytest.mark.parametrize("block", [64, 300, 4096])
def test_blocks_long_lines_and_no_final_newline(block):
    rng = random.Random(block)
    lines = [("x" * rng.choice([1, 5, 40, 200, 900])) for _ in range(200)]
    data = "\n".join(lines).encode()  # no final newline
    got = []
    for buf, end in pose_columns._blocks(io.BytesIO(data), block):
        assert bytes(buf[:pose_columns.PAD]) == pose_columns._FILLER
        got.append(bytes(buf[pose_columns.PAD:end]))
        assert got[-1].endswith(b"\n")
    assert b"".join(got) == data + b"\n"


def test_column_reader_on_a_stream_without_a_file_size(monkeypatch):
    """No fstat (a BytesIO): the arrays grow as blocks come, with the same values."""
    text = random_rows_file(random.Random(9), 3000, tum=False).split("\n", 1)[1]
    units: list[str | None] = ["ns"]
    args = (44, (2,), (4, 5, 6), 3, units, lambda first: [poses._converter("ns")], 10**6)
    monkeypatch.setattr(pose_columns, "BLOCK", 10_000)
    st, xyz, frame = pose_columns.read_columns(io.BytesIO(text.encode()), *args)
    rows = [line.split(",") for line in text.splitlines()]
    assert frame == "map" and st.tolist() == [int(r[2]) for r in rows]
    assert bits(xyz.ravel()) == bits([float(v) for r in rows for v in r[4:7]])
    with pytest.raises(pose_columns.TooMany):
        pose_columns.read_columns(io.BytesIO(text.encode()), *args[:-1], 2999)


PRINTABLE = [chr(c) for c in range(32, 127)]


@pytest.mark.parametrize("template", ["12.345", "-0.5", "7", "1234567.125", ".5", "3."])
def test_every_character_at_every_place_of_a_one_shape_column(path_kind, template):
    """A field differing from its column's shape by one character is read as float() reads
    it, or refused as float() refuses it (e.g. "12/345" is no 12.345)."""
    for i in range(len(template)):
        for ch in PRINTABLE:
            text = template[:i] + ch + template[i + 1:]
            try:
                want = float(text)
            except ValueError:
                want = math.inf
            if not math.isfinite(want):  # a bad row for the streaming reader
                with pytest.raises(pose_columns.Irregular):
                    pose_columns.float_column(*column([template, text, template]))
                continue
            got = pose_columns.float_column(*column([template, text, template]))
            assert bits(got) == bits([float(template), want, float(template)]), text


@pytest.mark.parametrize("template, unit", [("1650000000.123456789", "s"),
                                            ("1650000000123456789", "ns")])
def test_every_character_at_every_place_of_a_stamp(path_kind, template, unit):
    convert = poses._converter(unit)
    for i in range(len(template)):
        for ch in PRINTABLE:
            text = template[:i] + ch + template[i + 1:]
            try:
                want = convert(text)
            except ValueError:
                with pytest.raises(pose_columns.Irregular):
                    pose_columns.stamp_column(*column([template, text]), unit, convert)
                continue
            got = pose_columns.stamp_column(*column([template, text]), unit, convert)
            assert got.tolist() == [convert(template), want], text


@pytest.mark.parametrize("tum", [False, True])
def test_mutated_files_equal_the_streaming_reader(tmp_path, monkeypatch, tum):
    """One to three bytes changed, put in or taken out anywhere in a fixed-format file: the
    fast path gives what the streaming reader gives, or leaves the file to it."""
    rng = random.Random(11 + tum)
    head, rows = random_rows_file(random.Random(3), 40, tum).split("\n", 1)
    if tum:  # one shape a column
        rows = "".join(f"{line.split(' ', 1)[0]} {k % 7}.25 -0.5 1.0 0 0 0 1\n"
                       for k, line in enumerate(rows.splitlines()))
    good = head + "\n" + re.sub(r"[-+0-9.]+[eE][-+0-9]+", "2.5", rows)  # plain decimals
    path = tmp_path / "good.txt"
    path.write_text(good)
    with monkeypatch.context() as m:
        m.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
        assert len(load_poses(path)) == 40
    alphabet = "0123456789.-+ ,\n\t\r#\"eE_x\x00\x0b"
    for case in range(150):
        data = list(good)
        for _ in range(rng.randint(1, 3)):
            at = rng.randrange(len(data))
            action = rng.randrange(3)
            if action == 0:
                data[at] = rng.choice(alphabet)
            elif action == 1:
                data.insert(at, rng.choice(alphabet))
            else:
                del data[at]
        path = tmp_path / f"m{case}.txt"
        path.write_bytes("".join(data).encode())
        assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False), case

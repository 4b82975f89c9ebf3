"""Pose tables read by pandas are exact: every coordinate bit for bit what Python's float() makes
of its text, every stamp the very nanosecond the streaming reader's converter gives (never
through a float), and any file the fast reader takes gives what the streaming reader gives: on
the numbers real files hold (repr floats of rostopic, numpy.savetxt's '%.18e' of evo), on the
decimals next to the midpoints between doubles, on the ends of the ranges, and on random and
mutated files."""

import math
import random
import re
from decimal import Decimal, localcontext

import numpy as np
import pytest

from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats import _pose_fast, poses
from labelimg_rel.formats._pose_layout import INT64_MAX, NS, converter
from labelimg_rel.formats._stamp_digits import text_stamps
from labelimg_rel.formats.poses import load_poses

HEAD = "timestamp,x,y,z\n"
T0 = 1_650_000_000_000_000_000
PRINTABLE = [chr(c) for c in range(32, 127)]


@pytest.fixture(autouse=True)
def fast_for_every_size(monkeypatch):
    """The fast readers take small files too here (they leave files under 16 MB to the
    streaming reader, which is quicker than importing a library for them)."""
    monkeypatch.setattr(_pose_fast, "MIN_BYTES", 0)


@pytest.fixture(params=["_pose_arrow", "_pose_pandas"])
def backend(request, monkeypatch):
    """Each fast reader alone: pyarrow's CSV reader, pandas' C parser (skipped where its
    library is missing)."""
    pytest.importorskip({"_pose_arrow": "pyarrow.csv", "_pose_pandas": "pandas"}[request.param])
    monkeypatch.setattr(_pose_fast, "BACKENDS", (request.param,))
    return request.param


def bits(values) -> list[int]:
    return np.asarray(values, dtype=np.float64).view(np.int64).tolist()


def outcome(path, monkeypatch, fast: bool):
    """What load_poses gives with or without the fast reader (a refusal is its message)."""
    with monkeypatch.context() as m:
        if not fast:
            m.setattr(poses, "_load_fast", lambda *a: None)
        try:
            t = load_poses(path)
        except AnnotationFileError as exc:
            return ("refused", str(exc))
    r = t.report
    return (t.stamps_ns.tolist(), bits(t.xyz), t.layout, t.stamp_source, t.frame_id, r.rows,
            r.skipped, r.first_skipped_lines, r.duplicates, r.unsorted)


def fast_only(monkeypatch) -> None:
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))


def values_file(tmp_path, texts: list[str], name: str = "v.csv"):
    """A plain table with ``texts`` as x (y and z the texts reversed and shifted)."""
    n = len(texts)
    rows = "".join(f"{T0 + k * 10**7},{texts[k]},{texts[n - 1 - k]},{texts[(k + 7) % n]}\n"
                   for k in range(n))
    path = tmp_path / name
    path.write_text(HEAD + rows)
    return path


def pose_values(rng: np.random.Generator, n: int) -> np.ndarray:
    """Doubles as pose files hold them: random-walk positions, unit quaternion parts, values
    of every magnitude, round numbers; both signs."""
    walk = np.cumsum(rng.normal(scale=0.01, size=n)) + 0.5
    q = rng.normal(size=(n // 4 + 1, 4))
    quat = (q / np.linalg.norm(q, axis=1, keepdims=True)).ravel()[:n]
    spread = rng.choice([-1, 1], n) * 10.0 ** rng.uniform(-200, 200, n)
    round_ = rng.integers(-10**6, 10**6, n) / rng.choice([1, 2, 4, 8, 1000], n)
    return np.concatenate([walk, quat, spread, round_, -walk])


@pytest.mark.parametrize("style", ["repr", "%.18e", "%.18E", "%.6f"])
def test_real_tools_values_load_bit_for_bit(tmp_path, monkeypatch, style, backend):
    values = pose_values(np.random.default_rng(1), 40_000)
    texts = [repr(v) if style == "repr" else style % v for v in values.tolist()]
    path = values_file(tmp_path, texts)
    fast_only(monkeypatch)
    got = load_poses(path)
    assert bits(got.xyz[:, 0]) == bits([float(t) for t in texts])


def _sci(v: Decimal) -> str:
    sign, digits, exp = v.as_tuple()
    text = "".join(map(str, digits))
    return f"{'-' if sign else ''}{text[0]}.{text[1:] or '0'}e{len(digits) - 1 + exp:+03d}"


def midpoint_texts(rng: random.Random, n: int) -> list[str]:
    """Decimals at and a few units in the last digit next to the points halfway between
    adjacent doubles (17-19 significant digits), plain and in exponent notation."""
    out = []
    with localcontext() as ctx:
        ctx.prec = 1200
        for _ in range(n):
            d = float(rng.randrange(2**53, 2**63)) if rng.random() < 0.2 else \
                rng.choice([-1, 1]) * 10 ** rng.uniform(-8, 12)
            mid = (Decimal(d) + Decimal(math.nextafter(d, math.inf))) / 2
            if mid == mid.to_integral_value() and abs(mid) < 2**63:
                out += [str(int(mid)), _sci(mid.normalize())]
            for digits in (17, 18, 19):
                base = Decimal(f"{mid:.{digits - 1}e}")
                unit = Decimal(1).scaleb(base.adjusted() - digits + 1)
                for step in (-2, -1, 0, 1, 2):
                    v = base + step * unit
                    out += [_sci(v), f"{v:f}"]
    return out


def test_decimals_at_and_around_double_midpoints_load_bit_for_bit(tmp_path, monkeypatch,
                                                                  backend):
    texts = midpoint_texts(random.Random(3), 1500)
    path = values_file(tmp_path, texts)
    fast_only(monkeypatch)
    assert bits(load_poses(path).xyz[:, 0]) == bits([float(t) for t in texts])


ODD_VALUES = [
    "9999999999999999999", "18446744073709551616", "0.9999999999999999999", "9007199254740993",
    "1.234567890123456789e-28", "1234567890123456789e+08", "5e-324", "1e-400", "1e+400",
    "1.7976931348623157e+308", "2e+308", "0e+00", "-0.0", "1e200", "1e-200", "1.5e5", "1.5E-5",
    ".5", "5.", "+1.5", "-.25", "1_000.5", " 7", "7 ", "1.5e++05", "1.5e", "e5", "1..5", "-",
    "", "nan", "inf", "-Infinity", "0x10", "1.5f", "1,5", "1 2", "\u0661", "12\u00a0", "#5",
    '"5"', "5\x0b", "\x0c5"]


@pytest.mark.parametrize("text", ODD_VALUES, ids=range(len(ODD_VALUES)))
def test_odd_values_as_the_streaming_reader_reads_them(tmp_path, monkeypatch, text, backend):
    """Each among plain values: read as float() reads it, or the row skipped and counted."""
    texts = ["0.5", "1.25", text, "-3.5", "2.0"] * 3
    path = values_file(tmp_path, texts)
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)


def stamps_of(texts: list[str], unit: str) -> list[int | None]:
    convert = converter(unit)
    out: list[int | None] = []
    for t in texts:
        try:
            out.append(convert(t))
        except ValueError:
            out.append(None)
    return out


def check_stamps(texts: list[str], unit: str, refusals: int | None = None) -> None:
    """text_stamps gives the converter's nanoseconds, and refuses where it refuses (each
    refused text, or the first ``refusals`` of them)."""
    want = stamps_of(texts, unit)
    good = [t for t, w in zip(texts, want, strict=True) if w is not None]
    got = text_stamps(np.array(good, dtype=object), unit, converter(unit))
    assert got.dtype == np.int64 and got.tolist() == [w for w in want if w is not None]
    refused = [t for t, w in zip(texts, want, strict=True) if w is None]
    for t in refused[:refusals]:
        with pytest.raises(ValueError):
            text_stamps(np.array(["1", t], dtype=object), unit, converter(unit))


def random_stamp_texts(rng: random.Random, unit: str, n: int) -> list[str]:
    whole = {"s": 10, "ms": 13, "us": 16, "ns": 19}[unit]
    out = []
    for _ in range(n):
        w = str(rng.randint(10 ** (whole - 1), INT64_MAX // NS[unit] - 1))
        frac = "".join(rng.choice("0123456789") for _ in range(rng.choice([0, 1, 3, 6, 9, 12])))
        text = w if not frac and rng.random() < 0.5 else f"{w}.{frac}"
        out.append(rng.choice(["", "", "-", "+"]) + text)
    return out


def exponent_stamp_texts(rng: random.Random, n: int) -> list[str]:
    """'%.18e' of float seconds and other precisions, and digits exactly half a nanosecond
    (rounded half to even, as Decimal rounds them) or just under it."""
    out = []
    for _ in range(n):
        t = rng.choice([1_650_000_000.0 + rng.random() * 1e6, rng.random() * 1e8,
                        rng.random() * 100, rng.random(), 1e-9 * rng.randrange(1, 10**6)])
        out.append(rng.choice(["%.18e", "%.18e", "%.15e", "%.9e", "%.18E", "%.3e"]) % t)
        ns = rng.randrange(10**17, 10**18)
        out.append(f"{str(ns)[0]}.{str(ns)[1:]}5e+{len(str(ns)) - 10:02d}")
        out.append(f"{str(ns)[0]}.{str(ns)[1:]}4e+{len(str(ns)) - 10:02d}")
    return [rng.choice(["", "-", "+"]) + t if rng.random() < 0.2 else t for t in out]


@pytest.mark.parametrize("unit", ["s", "ms", "us", "ns"])
def test_text_stamps_are_the_streaming_readers_nanoseconds(unit):
    rng = random.Random(unit)
    check_stamps(random_stamp_texts(rng, unit, 3000) + exponent_stamp_texts(rng, 1500), unit)


@pytest.mark.parametrize("text", [
    "9223372036854775807", "9223372036854775808", "-9223372036854775808", "9223372036.854775807",
    "9223372037.0", "18446744073709551616", "9" * 30, "1.5e9", "1.5e+40", "1.5e-40", "0e-40",
    "0e-25", "5e-10", "1.5e-09", "-2.5e-09", "9.223372036854775807e+09", "9.3e+09",
    "1.650000000003099918e+09", "1e+999", "-1.5E+09", ".", "-.", "--5", "+-5", "1_000", "1e+0009",
    "0000000000000000000001", "1.5e-0", "\u0661\u0662", "\u00b2"])
def test_text_stamps_at_the_edges(text):
    for unit in ("s", "ms", "us", "ns"):
        check_stamps([text, "1650000000.5"], unit)


@pytest.mark.parametrize("half", [0, 1])
@pytest.mark.parametrize("template, unit", [("1650000000.123456789", "s"),
                                            ("1650000000123456789", "ns"),
                                            ("1.650000000123456789e+09", "s")])
def test_every_character_at_every_place_of_a_stamp(template, unit, half):
    """(In two halves of the places, each well under the suite's time for one test.)"""
    mid = len(template) // 2
    places = range(mid) if half == 0 else range(mid, len(template))
    texts = [template[:i] + ch + template[i + 1:] for i in places for ch in PRINTABLE]
    check_stamps(texts, unit)


def random_float_texts(rng: random.Random, n: int) -> list[str]:
    out = []
    for _ in range(n):
        v = rng.choice([rng.uniform(-2, 2), rng.uniform(-1e6, 1e6), rng.random() * 1e-6,
                        rng.randint(-10**6, 10**6), rng.random()])
        style = rng.randrange(6)
        if style == 0:
            out.append(repr(float(v)))
        elif style == 1:
            out.append(f"{v:.{rng.randrange(0, 16)}f}")
        elif style == 2:
            out.append(f"{v:.{rng.randrange(1, 8)}g}")
        elif style == 3:
            out.append(f"{rng.choice(['', '+', '-'])}{rng.randint(0, 10**8)}")
        elif style == 4:
            digits = "".join(rng.choice("0123456789") for _ in range(rng.randint(1, 22)))
            cut = rng.randint(0, len(digits))
            out.append(f"{rng.choice(['', '-'])}{digits[:cut]}.{digits[cut:]}")
        else:
            out.append(rng.choice(["0", "-0", "0.0", "-0.0", ".5", "5.", "-.25", "+1.5",
                                   "00012.50", "0.30000000000000004", "9007199254740993"]))
    return out


def random_rows_file(rng: random.Random, rows: int, tum: bool) -> str:
    texts = random_float_texts(rng, 3 * rows)
    if tum:
        lines = ["# timestamp tx ty tz qx qy qz qw\n"]
        for k in range(rows):
            ns = T0 + k * 10_000_000 + rng.randint(0, 999)
            lines.append(f"{ns // 10**9}.{ns % 10**9:09d} {texts[3 * k]} "
                         f"{texts[3 * k + 1]} {texts[3 * k + 2]} 0 0 0 1\n")
        return "".join(lines)
    lines = ["%time,field.header.seq,field.header.stamp,field.header.frame_id,"
             "field.pose.position.x,field.pose.position.y,field.pose.position.z\n"]
    for k in range(rows):
        ns = T0 + k * 10_000_000
        lines.append(f"{ns + 1500},{k},{ns},map,{texts[3 * k]},{texts[3 * k + 1]},"
                     f"{texts[3 * k + 2]}\n")
    return "".join(lines)


@pytest.mark.parametrize("tum", [False, True])
def test_random_files_equal_the_streaming_reader_and_take_the_fast_path(tmp_path, monkeypatch,
                                                                         tum, backend):
    path = tmp_path / "p.txt"
    path.write_text(random_rows_file(random.Random(int(tum)), 4000, tum))
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)
    fast_only(monkeypatch)
    assert len(load_poses(path)) == 4000


def test_whitespace_gap_column_left_empty_as_the_streaming_reader_reads_it(tmp_path,
                                                                         monkeypatch, backend):
    """str.split() merges two spaces: an empty unread column before a read one shifts the
    columns of that row (a short row for the streaming reader: skipped and counted)."""
    rows = "".join(f"{1650000000 + k}.5 j{k} {k} 2 3\n" for k in range(30))
    path = tmp_path / "gap.txt"
    path.write_text("# timestamp junk tx ty tz\n" + rows.replace(" j7 ", "  "))
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)
    assert load_poses(path).report.skipped == 1


@pytest.mark.parametrize("tum", [False, True])
def test_mutated_files_equal_the_streaming_reader(tmp_path, monkeypatch, tum, backend):
    """One to three bytes changed, put in or taken out anywhere: the fast reader gives what
    the streaming reader gives, or leaves the file to it."""
    rng = random.Random(11 + tum)
    head, rows = random_rows_file(random.Random(3), 40, tum).split("\n", 1)
    good = head + "\n" + re.sub(r"[-+0-9.]+[eE][-+0-9]+", "2.5", rows)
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


def one_shape_column(kind: str) -> list[str]:
    rng = random.Random(f"9{kind}")
    if kind == "evo":
        return ["%.18e" % (1_650_000_000 + rng.random() * 1e6) for _ in range(3000)]
    if kind == "ties":
        whole = [str(rng.randrange(10**17, 10**18)) for _ in range(3000)]
        return [f"{ns[0]}.{ns[1:]}5e+{len(ns) - 10:02d}" for ns in whole]
    if kind == "fixed":
        return [f"{1_650_000_000 + k}.{rng.randrange(10**9):09d}" for k in range(3000)]
    return [str(T0 + rng.randrange(10**15)) for _ in range(3000)]


@pytest.mark.parametrize("kind", ["evo", "ties", "fixed", "integer_ns"])
@pytest.mark.parametrize("unit", ["s", "ns"])
def test_one_shape_stamp_columns_are_exact(monkeypatch, unit, kind):
    """Fixed-format writers ('%.18e' of evo, '%.9f', integer ns) give columns of one shape,
    read by numpy's integer parser on the digits: the same nanoseconds, ties rounded to even."""
    from labelimg_rel.formats import _stamp_digits

    rows_read_by_place = []
    real = _stamp_digits._by_place
    monkeypatch.setattr(_stamp_digits, "_by_place",
                        lambda m: rows_read_by_place.append(len(m)) or real(m))
    check_stamps(one_shape_column(kind), unit, refusals=100)  # ('s' refuses 19-digit ns)
    # only the column's first text (and the two-text refusal checks) were read by place
    assert rows_read_by_place and max(rows_read_by_place) <= 2

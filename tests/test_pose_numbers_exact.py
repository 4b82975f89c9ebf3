"""The exactness of pose_numbers on the numbers real files hold, bit for bit against Python's
float() (and parse_stamp for stamps): millions of repr floats (rostopic echo -p), numpy.savetxt's
'%.18e' (evo), decimals at and around the midpoints between adjacent doubles (where converting
an 80-bit result to float64 rounds twice), the ends of the ranges the extended path takes, and
signs; each through the extended-precision path and, with it turned off, the float64 path that
other platforms have."""

import math
import random
from decimal import Decimal, localcontext

import numpy as np
import pytest

from labelimg_rel.formats import pose_columns, pose_digits, pose_numbers, poses
from labelimg_rel.formats.poses import load_poses
from tests.test_pose_fast_path import outcome
from tests.test_pose_speed_paths import bits, column

CHUNK = 250_000  # fields a call: a block of text of some MB


@pytest.fixture(params=["extended", "float64"])
def precision(request, monkeypatch):
    """Each test through the x87 extended path (where the platform has it) and without."""
    if request.param == "extended" and not pose_numbers.EXTENDED:
        pytest.skip("no 80-bit long double here")
    monkeypatch.setattr(pose_numbers, "EXTENDED", request.param == "extended")
    return request.param


def read_floats(texts: list[str]) -> np.ndarray:
    return np.concatenate([pose_columns.float_column(*column(texts[i:i + CHUNK]))
                           for i in range(0, len(texts), CHUNK)])


def halfway_count(texts: list[str]) -> int:
    """How many texts the extended path sends to float() as exactly halfway in 64 bits."""
    d = pose_digits.parse_decimal(*column(texts))
    k = d.decimals if d.exp is None else d.decimals - d.exp
    keep = np.flatnonzero(np.abs(k) <= 27) if d.redo is None else \
        np.flatnonzero(~d.redo & (np.abs(k) <= 27))
    return int(pose_numbers._scaled_long(d.mantissa[keep], np.asarray(k)[keep])[1].sum())


def pose_values(rng: np.random.Generator, n: int) -> np.ndarray:
    """Doubles as pose files hold them: random-walk positions, unit quaternion parts, values
    of every magnitude the extended path takes, round numbers; both signs."""
    walk = np.cumsum(rng.normal(scale=0.01, size=n)) + 0.5
    q = rng.normal(size=(n // 4 + 1, 4))
    quat = (q / np.linalg.norm(q, axis=1, keepdims=True)).ravel()[:n]
    spread = rng.choice([-1, 1], n) * 10.0 ** rng.uniform(-9, 9, n)
    round_ = rng.integers(-10**6, 10**6, n) / rng.choice([1, 2, 4, 8, 1000], n)
    return np.concatenate([walk, quat, spread, round_, -walk])


def test_the_extended_path_is_found_on_x86_64_linux():
    info = np.finfo(np.longdouble)
    if info.nmant != 63 or np.dtype(np.longdouble).itemsize != 16:
        pytest.skip("long double is not the x87 format here")
    assert pose_numbers.EXTENDED


def test_millions_of_repr_floats_bit_for_bit(precision):
    n = 500_000 if precision == "extended" else 40_000  # 5 kinds: 2.5 M and 200 k values
    values = pose_values(np.random.default_rng(1), n)
    texts = [repr(v) for v in values.tolist()]  # repr round-trips: float(text) is the value
    assert bits(read_floats(texts)) == bits(values)
    assert sum(len(t.lstrip("-").replace(".", "").lstrip("0")) >= 16 for t in texts[:1000]) > 900


def test_savetxt_18e_texts_bit_for_bit(precision):
    """evo's files: 19 significant digits and an exponent, every number."""
    n = 200_000 if precision == "extended" else 20_000
    values = pose_values(np.random.default_rng(2), n)
    texts = ["%.18e" % v for v in values.tolist()]
    assert bits(read_floats(texts)) == bits([float(t) for t in texts])
    upper = [t.upper() for t in texts[:50_000]]  # '%.18E'
    assert bits(read_floats(upper)) == bits([float(t) for t in upper])


def _sci(v: Decimal) -> str:
    """``v`` as d.ddd...e+XX (two exponent digits at least, as C and numpy write)."""
    sign, digits, exp = v.as_tuple()
    text = "".join(map(str, digits))
    return f"{'-' if sign else ''}{text[0]}.{text[1:] or '0'}e{len(digits) - 1 + exp:+03d}"


def midpoint_texts(rng: random.Random, n: int) -> list[str]:
    """Decimals at and next to the points halfway between adjacent doubles: the midpoint
    rounded to 17-19 significant digits, its neighbours a few units in the last digit away
    (on both sides of the midpoint, some of them within 2**-64 of it), in plain and
    exponent notation, and the exact midpoints that have 19 digits (integers above 2**53)."""
    out = []
    with localcontext() as ctx:
        ctx.prec = 1200
        for _ in range(n):
            if rng.random() < 0.2:
                d = float(rng.randrange(2**53, 2**63))
            else:
                d = rng.choice([-1, 1]) * 10 ** rng.uniform(-8, 12)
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


def test_decimals_at_and_around_double_midpoints(precision):
    texts = midpoint_texts(random.Random(3), 6000 if precision == "extended" else 1500)
    assert bits(read_floats(texts)) == bits([float(t) for t in texts])
    if precision == "extended":  # the double-rounding hazard was really met (and avoided)
        assert halfway_count(texts) > 100


@pytest.mark.parametrize("sign", ["", "-"])
def test_the_ends_of_the_ranges(precision, sign):
    """The largest mantissas (19 and 20 digits, 2**64 and past), the largest powers of ten the
    extended path takes (10**27) and just beyond, and far values float64 itself ends at."""
    texts = ["9999999999999999999", "18446744073709551615", "18446744073709551616",
             "1844674407370955161", "9223372036854775807", "9223372036854775808",
             "0.9999999999999999999", "9.999999999999999999", "1.000000000000000000",
             "9007199254740993", "9007199254740992.5", "0.30000000000000004",
             "1.234567890123456789e-27", "1.234567890123456789e-28", "1234567890123456789e-27",
             "1234567890123456789e+08", "9.999999999999999999e+26", "9.999999999999999999e+27",
             "1e-27", "1e+27", "1e-28", "1e+28", "5e-324", "2.2250738585072014e-308",
             "1.7976931348623157e+308", "1e-400", "4.9406564584124654e-324", "0.0", "0",
             "0e+00", "0.000000000000000000e+00", "1.5e+100", "1.5e-100", "123456789.0",
             "0.00031031673683779015", "0.000000000000000000001234", "12345678.123456789"]
    texts = [sign + t for t in texts]
    assert bits(pose_columns.float_column(*column(texts))) == bits([float(t) for t in texts])


@pytest.mark.parametrize("text", ["1.5e+5", "1.5e5", "1.5e+005", "1e+100", "1E-100", "1.5e++05",
                                  "1.5e+0x", "e+05", "1.5e", "1.5e-", "1.5e+05.5", "1..5e+05",
                                  ".5e+05", "5.e+05", "+1.5e+05", "-1.5E-05", "1.5e-05x",
                                  "1.5f+05", "1.5e*05", "1.5e,05", "1.5e+5a", "1.5 e+05",
                                  "-e-05", "1e+999", "nan", "1.5e+0"])
def test_exponent_forms_as_float_reads_them(precision, text):
    """An exponent in a column of plain numbers or of '%.18e' ones: read as float() reads it,
    or refused (then the streaming reader has a bad row) where float() refuses it."""
    try:
        want = float(text)
    except ValueError:
        want = math.inf
    for template in ("0.5", "5.000000000000000000e-01"):
        texts = [template, text, template]
        if not math.isfinite(want):
            with pytest.raises(pose_columns.Irregular):
                pose_columns.float_column(*column(texts))
        else:
            got = pose_columns.float_column(*column(texts))
            assert bits(got) == bits([0.5, want, 0.5]), (template, text)


def stamp_texts(rng: random.Random, n: int) -> list[str]:
    """Stamps in exponent notation as numpy.savetxt and others write them: '%.18e' of float
    seconds (every epoch decade), other precisions and exponents, signs, and digits halfway
    below a nanosecond (Decimal rounds those half to even)."""
    out = []
    for _ in range(n):
        t = rng.choice([1_650_000_000.0 + rng.random() * 1e6, rng.random() * 1e8,
                        rng.random() * 100, rng.random(), 1e-9 * rng.randrange(1, 10**6)])
        out.append(rng.choice(["%.18e", "%.18e", "%.15e", "%.9e", "%.18E", "%.3e"]) % t)
        ns = rng.randrange(10**17, 10**18)  # whole ns and then exactly half a ns, as seconds
        out.append(f"{str(ns)[0]}.{str(ns)[1:]}5e+{len(str(ns)) - 10:02d}")
        out.append(f"{str(ns)[0]}.{str(ns)[1:]}4e+{len(str(ns)) - 10:02d}")
    return [rng.choice(["", "-", "+"]) + t if rng.random() < 0.2 else t for t in out]


@pytest.mark.parametrize("unit", ["s", "ms", "us", "ns"])
def test_exponent_stamps_are_the_nanoseconds_parse_stamp_gives(unit):
    texts = stamp_texts(random.Random(unit), 4000)
    convert = poses._converter(unit)
    want = []
    for t in texts:
        try:
            want.append(convert(t))
        except ValueError:
            want.append(None)
    good = [t for t, w in zip(texts, want, strict=True) if w is not None]
    got = pose_columns.stamp_column(*column(good), unit, convert)
    assert got.tolist() == [w for w in want if w is not None]
    one_decade = [t for t in good if t.startswith("1.65") and t.endswith("e+09")]
    assert len(one_decade) > 100  # the one-exponent column path
    got = pose_columns.stamp_column(*column(one_decade), unit, convert)
    assert got.tolist() == [convert(t) for t in one_decade]


@pytest.mark.parametrize("text", ["1.5e+40", "1.5e-40", "0e-40", "0e-25", "5e-10", "1.5e-09",
                                  "-2.5e-09", "9.223372036854775807e+09", "9.3e+09",
                                  "1.650000000003099918e+09", "1e+999", "1.5e+5", "-1.5E+09"])
def test_exponent_stamps_at_the_edges(text):
    for unit in ("s", "ns"):
        convert = poses._converter(unit)
        try:
            want = convert(text)
        except ValueError:
            with pytest.raises(pose_columns.Irregular):
                pose_columns.stamp_column(*column(["1.0e+00", text]), unit, convert)
            continue
        assert pose_columns.stamp_column(*column(["1.0e+00", text]), unit, convert).tolist() \
            == [convert("1.0e+00"), want]


def rostopic_repr(rng: np.random.Generator, rows: int) -> str:
    xyz = np.cumsum(rng.normal(scale=0.01, size=(rows, 3)), axis=0) + (0.5, -0.1, 0.3)
    q = rng.normal(size=(rows, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    t0 = 1_650_000_000_000_000_000
    head = ("%time,field.header.seq,field.header.stamp,field.header.frame_id,"
            "field.pose.position.x,field.pose.position.y,field.pose.position.z,"
            "field.pose.orientation.x,field.pose.orientation.y,field.pose.orientation.z,"
            "field.pose.orientation.w\n")
    return head + "".join(
        f"{t0 + k * 10**7 + 1500},{k},{t0 + k * 10**7},map,{p[0]!r},{p[1]!r},{p[2]!r},"
        f"{o[0]!r},{o[1]!r},{o[2]!r},{o[3]!r}\n"
        for k, (p, o) in enumerate(zip(xyz.tolist(), q.tolist(), strict=True)))


def evo_tum(rng: np.random.Generator, rows: int, path) -> None:
    xyz = np.cumsum(rng.normal(scale=0.01, size=(rows, 3)), axis=0)
    q = rng.normal(size=(rows, 4))
    stamps = 1_650_000_000.0 + np.arange(rows) * 0.01 + 0.0031
    np.savetxt(path, np.column_stack((stamps, xyz, q / np.linalg.norm(q, axis=1)[:, None])),
               delimiter=" ")


@pytest.mark.parametrize("kind", ["rostopic", "evo"])
def test_realistic_files_take_the_fast_path_and_equal_the_streaming_reader(
        tmp_path, monkeypatch, precision, kind):
    path = tmp_path / f"{kind}.txt"
    rng = np.random.default_rng(5)
    if kind == "rostopic":
        path.write_text(rostopic_repr(rng, 5000))
    else:
        evo_tum(rng, 5000, path)
    monkeypatch.setattr(pose_columns, "BLOCK", 50_000)  # many blocks
    assert outcome(path, monkeypatch, True) == outcome(path, monkeypatch, False)
    monkeypatch.setattr(poses, "_load_stream", lambda *a: pytest.fail("streaming reader used"))
    assert len(load_poses(path)) == 5000


@pytest.mark.parametrize("template", ["1.25", "-0.5", "12.345", "-98.76543210987654321",
                                      "123.0", "0.000000000000000000012345"])
def test_every_character_at_every_place_with_one_point_place(monkeypatch, template):
    """Columns whose points are all at one place (1-3 digits before it) take the single-byte
    path for those digits: any character anywhere reads as float() reads it, or is refused."""
    places = []
    real = pose_digits._one_point_place
    monkeypatch.setattr(pose_digits, "_same_shape", lambda *a: None)
    monkeypatch.setattr(pose_digits, "_one_point_place",
                        lambda *a: places.append(real(*a)) or places[-1])
    tail = template + "0" * 12  # the same place, and no field near the block's end
    for i in range(len(template)):
        for ch in [chr(c) for c in range(32, 127)]:
            text = template[:i] + ch + template[i + 1:]
            try:
                want = float(text)
            except ValueError:
                want = math.inf
            texts = [template, text, "-" + template.lstrip("-"), tail]
            if not math.isfinite(want):
                with pytest.raises(pose_columns.Irregular):
                    pose_columns.float_column(*column(texts))
                continue
            got = pose_columns.float_column(*column(texts))
            assert bits(got) == bits([float(t) for t in texts]), text
    assert sum(p is not None for p in places) > len(places) // 2

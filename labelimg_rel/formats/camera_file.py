"""Camera files: our ``camera.json``, and ROS ``camera_info`` (JSON, or the small YAML subset ROS
and OpenCV write) with a camera-from-base transform. Any problem is an AnnotationFileError with a
one-line reason; writes are atomic (read-only targets refused, modes kept)."""

from __future__ import annotations

import json
import os

import numpy as np

from ..atomic import atomic_write_text
from ..camera import (
    DISTORTION_MODELS,
    EXTRINSIC_KEYS,
    FORMAT,
    INVERSE_EXTRINSIC_KEYS,
    VERSION,
    CalibrationResult,
    Camera,
)
from ..errors import AnnotationFileError
from .common import read_file_bytes

# A camera file is a few dozen lines; a bigger one is not a camera (and a 200k-line YAML with an
# unclosed bracket kept the parser busy for a minute).
MAX_CAMERA_BYTES, MAX_CAMERA_LINES = 256 * 1024, 2000
MAX_CAMERA_VALUE = 1e12  # pixels, metres: anything larger overflows the projection


def _mat(value: object, shape: tuple[int, int], key: str) -> np.ndarray:
    """A matrix given as {rows, cols, data}, a flat list or nested lists."""
    if isinstance(value, dict):
        if "data" not in value:
            raise ValueError(f"{key}: no 'data' list")
        rows, cols = value.get("rows", shape[0]), value.get("cols", shape[1])
        if (rows, cols) != shape:
            raise ValueError(f"{key}: is {rows}x{cols}, expected {shape[0]}x{shape[1]}")
        value = value["data"]
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{key}: not a list of numbers") from None
    if a.size == shape[0] * shape[1] and np.isfinite(a).all() \
            and np.abs(a).max() > MAX_CAMERA_VALUE:
        raise ValueError(f"{key}: holds {np.abs(a).max():.3g}, beyond any camera (at most "
                         f"{MAX_CAMERA_VALUE:g})")
    if a.size != shape[0] * shape[1] or a.ndim not in (1, 2) or not np.isfinite(a).all():
        raise ValueError(f"{key}: expected {shape[0]}x{shape[1]} finite numbers, got "
                         f"{a.size} value(s)")
    return a.reshape(shape)


def _first(doc: dict, keys: tuple[str, ...]) -> tuple[str, object] | None:
    return next(((k, doc[k]) for k in keys if doc.get(k) is not None), None)


def _size(doc: dict) -> tuple[int, int] | None:
    w = doc.get("image_width", doc.get("width"))
    h = doc.get("image_height", doc.get("height"))
    if isinstance(w, int) and isinstance(h, int) and w > 0 and h > 0:
        return w, h
    return None


def _rigid(T: np.ndarray, key: str) -> tuple[np.ndarray, np.ndarray]:
    R = T[:3, :3]
    if not np.allclose(T[3], [0, 0, 0, 1]):
        raise ValueError(f"{key}: last row must be 0 0 0 1")
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-4) or np.linalg.det(R) <= 0:
        raise ValueError(f"{key}: the 3x3 part is not a rotation")
    return R, T[:3, 3]


def _camera_from_doc(doc: object, path: str) -> Camera:
    if not isinstance(doc, dict):
        raise ValueError("expected a mapping of keys at the top level")
    if isinstance(doc.get("camera_info"), dict):
        doc = {**doc["camera_info"], **{k: v for k, v in doc.items() if k != "camera_info"}}
    dist = _first(doc, ("D", "d", "distortion_coefficients"))
    D = None
    if dist is not None:
        d = dist[1]["data"] if isinstance(dist[1], dict) and "data" in dist[1] else dist[1]
        try:
            D = np.asarray(d, dtype=np.float64).ravel()
        except (TypeError, ValueError):
            raise ValueError(f"{dist[0]}: not a list of numbers") from None
        if not np.isfinite(D).all():
            raise ValueError(f"{dist[0]}: not finite")
    model = doc.get("distortion_model") or None
    if D is not None and np.any(D) and model not in DISTORTION_MODELS:
        raise ValueError(f"distortion model {model!r} not supported (accepted: "
                         f"{', '.join(DISTORTION_MODELS)}); undistort or zero the coefficients")
    if doc.get("format") == FORMAT:
        version = doc.get("version", VERSION)
        if not isinstance(version, int) or version > VERSION:
            raise ValueError(f"camera file version {version!r} is not one this tool reads")
        P = _mat(doc.get("P"), (3, 4), "P")
        cam = Camera(P, image_size=_size(doc), source=str(doc.get("source") or path))
        if all(doc.get(k) is not None for k in "KRt"):
            cam.K, cam.R = _mat(doc["K"], (3, 3), "K"), _mat(doc["R"], (3, 3), "R")
            cam.t = _mat(doc["t"], (1, 3), "t").ravel()
            KRt = cam.K @ np.hstack([cam.R, cam.t[:, None]])
            if not np.allclose(KRt / np.linalg.norm(KRt), P / np.linalg.norm(P), atol=1e-6):
                raise ValueError("P disagrees with K [R | t]; remove one of them")
            cam.D, cam.distortion_model = D, model
        return cam
    k = _first(doc, ("camera_matrix", "K", "k"))
    if k is None:
        raise ValueError("no intrinsics: expected camera_matrix, K or k (or our "
                         f"\"format\": \"{FORMAT}\" file)")
    K = _mat(k[1], (3, 3), k[0])
    if K[0, 0] <= 0 or K[1, 1] <= 0 or not np.allclose(K[2], [0, 0, 1]):
        raise ValueError(f"{k[0]}: not a calibrated camera matrix (focal lengths must be "
                         "positive, last row 0 0 1)")
    ext = _first(doc, EXTRINSIC_KEYS)
    inv = _first(doc, INVERSE_EXTRINSIC_KEYS)
    if ext is None and inv is None:
        raise ValueError("no camera-from-base transform: add a 4x4 "
                         f"{' or '.join(EXTRINSIC_KEYS + INVERSE_EXTRINSIC_KEYS)}")
    key, value = ext if ext is not None else inv  # type: ignore[misc]
    T = _mat(value, (4, 4), key)
    if ext is None:
        T = np.linalg.inv(T)
    R, t = _rigid(T, key)
    return Camera.from_krt(K, R, t, image_size=_size(doc), source=path, D=D,
                           distortion_model=model)


def load_camera(path: str | os.PathLike[str]) -> Camera:
    """Our camera.json, or ROS camera_info (JSON, or YAML as ROS writes it) with a camera-from-
    base transform. Any problem is an AnnotationFileError with a one-line reason."""
    path = os.fspath(path)
    data = read_file_bytes(path, MAX_CAMERA_BYTES)  # a FIFO, a device, a huge file: refused
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise AnnotationFileError(path, f"cannot read: not UTF-8 text ({exc.reason} at byte "
                                        f"{exc.start})") from exc
    if text.count("\n") > MAX_CAMERA_LINES:
        raise AnnotationFileError(path, f"has {text.count(chr(10)):,} lines; a camera file has "
                                        f"a few dozen (at most {MAX_CAMERA_LINES}): not a "
                                        "camera file")
    try:
        if not text.strip():
            raise ValueError("empty file")
        if path.lower().endswith(".json") or text.lstrip().startswith("{"):
            try:
                doc = json.loads(text)
            except json.JSONDecodeError as exc:
                raise ValueError(f"not valid JSON: line {exc.lineno} column {exc.colno}: "
                                 f"{exc.msg}") from None
        else:
            doc = parse_yaml(text)
        return _camera_from_doc(doc, path)
    except (ValueError, TypeError, KeyError, IndexError, RecursionError,
            np.linalg.LinAlgError) as exc:
        raise AnnotationFileError(path, str(exc).splitlines()[0]) from None


def camera_to_dict(camera: Camera, result: CalibrationResult | None = None) -> dict:
    doc: dict = {"format": FORMAT, "version": VERSION, "source": camera.source}
    if camera.image_size is not None:
        doc["image_width"], doc["image_height"] = camera.image_size
    doc["P"] = camera.P.tolist()
    if camera.K is not None and camera.R is not None and camera.t is not None:
        doc.update(K=camera.K.tolist(), R=camera.R.tolist(), t=camera.t.tolist())
        if camera.D is not None:
            doc.update(distortion_model=camera.distortion_model, D=camera.D.tolist())
    if result is not None:
        doc["calibration"] = {
            "points": result.n_points, "inliers": result.n_inliers,
            "rms_px": round(result.rms_px, 4),
            "threshold_px": None if result.threshold_px is None else round(result.threshold_px, 4),
            "clock_offset_ms": result.offset_ms,
            "residuals_px": [round(float(r), 4) for r in result.residuals_px],
            "inlier": [bool(b) for b in result.inliers],
        }
    return doc


def save_camera(camera: Camera, path: str | os.PathLike[str],
                result: CalibrationResult | None = None) -> None:
    """Write camera.json atomically (read-only targets are refused, modes kept)."""
    atomic_write_text(path, _dumps(camera_to_dict(camera, result)) + "\n")


def _dumps(value: object, indent: str = "") -> str:
    """JSON with one key, or one matrix row, a line: readable and diffable."""
    inner = indent + "  "
    if isinstance(value, dict) and value:
        body = ",\n".join(f"{inner}{json.dumps(k)}: {_dumps(v, inner)}" for k, v in value.items())
        return "{\n" + body + "\n" + indent + "}"
    if isinstance(value, list) and value and all(isinstance(v, list) for v in value):
        return "[\n" + ",\n".join(inner + json.dumps(v) for v in value) + "\n" + indent + "]"
    return json.dumps(value)


def _scalar(tok: str) -> object:
    tok = tok.strip()
    if tok.startswith("!"):  # a tag such as !!opencv-matrix or !!float
        tok = tok.split(None, 1)[1] if " " in tok else ""
    if len(tok) >= 2 and tok[0] == tok[-1] and tok[0] in "'\"":
        return tok[1:-1]
    low = tok.lower()
    if low in ("", "~", "null"):
        return None
    if low in ("true", "false"):
        return low == "true"
    for conv in (int, float):
        try:
            return conv(tok)
        except ValueError:
            pass
    return tok


def _flow(text: str, i: int) -> tuple[object, int]:
    """A flow value ([...], {...} or a scalar) starting at text[i]; returns (value, next index)."""
    while i < len(text) and text[i] == " ":
        i += 1
    if i < len(text) and text[i] in "[{":
        close, items, j = "]" if text[i] == "[" else "}", [], i + 1
        while True:
            while j < len(text) and text[j] in " ,":
                j += 1
            if j >= len(text):
                raise ValueError(f"unclosed {text[i]!r}")
            if text[j] == close:
                break
            if close == "}":
                colon = text.index(":", j)
                key = str(_scalar(text[j:colon]))
                val, j = _flow(text, colon + 1)
                items.append((key, val))
            else:
                val, j = _flow(text, j)
                items.append(val)  # type: ignore[arg-type]  # a list, not pairs
        return (dict(items) if close == "}" else items), j + 1
    j = i
    while j < len(text) and text[j] not in ",]}":
        j += 1
    return _scalar(text[i:j]), j


def parse_yaml(text: str) -> dict:
    """The YAML subset ROS and OpenCV write for camera_info: nested block mappings, flow lists and
    mappings (may span lines), block lists of scalars, scalars, comments, tags; first document."""
    lines: list[tuple[int, str, int]] = []
    pending = ""
    for no, raw in enumerate(text.splitlines(), 1):
        body = raw.split(" #", 1)[0].rstrip() if "#" in raw else raw.rstrip()
        if body.lstrip().startswith("#") or body.startswith("%"):
            continue
        if body.strip() in ("---", "..."):
            if lines or pending:
                break
            continue
        if not body.strip():
            continue
        if "\t" in body[:len(body) - len(body.lstrip())]:
            raise ValueError(f"line {no}: tab indentation is not YAML")
        if pending:
            pending += " " + body.strip()
        else:
            pending, start, indent = body.strip(), no, len(body) - len(body.lstrip())
        if pending.count("[") + pending.count("{") <= pending.count("]") + pending.count("}"):
            lines.append((indent, pending, start))
            pending = ""
    if pending:
        raise ValueError(f"line {start}: unclosed bracket")
    value, i = _block(lines, 0, 0)
    if i < len(lines):
        raise ValueError(f"line {lines[i][2]}: unexpected indentation")
    if not isinstance(value, dict):
        raise ValueError("expected a mapping of keys at the top level")
    return value


def _block(lines: list[tuple[int, str, int]], i: int, indent: int) -> tuple[object, int]:
    if i < len(lines) and lines[i][1].startswith("- "):
        items = []
        while i < len(lines) and lines[i][0] == indent and lines[i][1].startswith("- "):
            items.append(_flow(lines[i][1], 2)[0])
            i += 1
        return items, i
    out: dict = {}
    while i < len(lines) and lines[i][0] == indent:
        ind, body, no = lines[i]
        key, colon, rest = body.partition(":")
        if not colon or body.startswith(("- ", "&", "*", "|", ">")):
            raise ValueError(f"line {no}: unsupported YAML (expected 'key: value')")
        key, rest = str(_scalar(key)), rest.strip()
        if rest.startswith("!"):
            rest = rest.split(None, 1)[1] if " " in rest else ""
        i += 1
        if rest:
            if rest[0] in "|>&*":
                raise ValueError(f"line {no}: unsupported YAML ({rest[0]!r})")
            if rest[0] not in "[{":
                out[key] = _scalar(rest)
                continue
            val, end = _flow(rest, 0)
            if rest[end:].strip():
                raise ValueError(f"line {no}: unexpected text after the value")
            out[key] = val
        elif i < len(lines) and (lines[i][0] > indent or
                                 (lines[i][0] == indent and lines[i][1].startswith("- "))):
            out[key], i = _block(lines, i, lines[i][0])
        else:
            out[key] = None
    return out, i

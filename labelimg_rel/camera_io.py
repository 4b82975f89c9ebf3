"""Cameras to and from files: the camera a camera document describes, and the document of a
camera (formats/camera_file.py reads and writes the documents: JSON, or ROS/OpenCV YAML)."""

from __future__ import annotations

import os

import numpy as np

from .camera import (
    DISTORTION_MODELS,
    EXTRINSIC_KEYS,
    FORMAT,
    INVERSE_EXTRINSIC_KEYS,
    VERSION,
    CalibrationResult,
    Camera,
)
from .errors import AnnotationFileError
from .formats.camera_file import read_camera_doc, write_camera_doc

MAX_CAMERA_VALUE = 1e12  # pixels, metres: anything larger overflows the projection


def load_camera(path: str | os.PathLike[str]) -> Camera:
    """Our camera.json, or ROS camera_info (JSON, or YAML as ROS and OpenCV write it) with a
    camera-from-base transform. Any problem is an AnnotationFileError with a one-line reason."""
    path = os.fspath(path)
    doc = read_camera_doc(path)
    try:
        return camera_from_doc(doc, path)
    except (ValueError, TypeError, KeyError, IndexError, RecursionError,
            np.linalg.LinAlgError) as exc:
        raise AnnotationFileError(path, str(exc).splitlines()[0]) from None


def save_camera(camera: Camera, path: str | os.PathLike[str],
                result: CalibrationResult | None = None) -> None:
    """Write camera.json atomically (read-only targets are refused, modes kept)."""
    write_camera_doc(path, camera_to_dict(camera, result))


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


def camera_from_doc(doc: object, path: str) -> Camera:
    """The camera a camera document describes (our format, or ROS/OpenCV camera_info with a
    camera-from-base transform); ValueError with a one-line reason otherwise."""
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

"""Camera files as plain documents: our ``camera.json``, and ROS ``camera_info`` as JSON or as
the YAML ROS and OpenCV write (OpenCV's ``%YAML:1.0`` header and ``!!opencv-matrix`` tags
included), read with ruamel.yaml's safe loader. The camera model is built from the document by
the core (camera_io.py). Any problem is an AnnotationFileError with a one-line reason; writes are
atomic (read-only targets refused, modes kept)."""

from __future__ import annotations

import json
import os
import re
from typing import Any

from ..atomic import atomic_write_text
from ..errors import AnnotationFileError

_OPENCV_TAGS = ("tag:yaml.org,2002:opencv-matrix", "tag:yaml.org,2002:opencv-nd-matrix")
_OPENCV_HEADER = re.compile(r"^%YAML:\d+\.\d+[ \t]*$", re.MULTILINE)  # not a YAML directive


def read_camera_doc(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The top-level mapping of a camera file (JSON, or YAML: the first document)."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise AnnotationFileError(path, f"cannot read: {reason}") from exc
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
        if not isinstance(doc, dict):
            raise ValueError("expected a mapping of keys at the top level")
        return doc
    except (ValueError, RecursionError) as exc:
        raise AnnotationFileError(path, str(exc).splitlines()[0]) from None


def write_camera_doc(path: str | os.PathLike[str], doc: dict[str, Any]) -> None:
    """The document as JSON, one key or matrix row a line, written atomically."""
    atomic_write_text(path, _dumps(doc) + "\n")


def parse_yaml(text: str) -> Any:
    """The first YAML document of ``text`` as plain dicts, lists and scalars (ruamel.yaml's
    safe loader, YAML 1.2). OpenCV's matrices are mappings of rows, cols, dt and data. Anchors
    and aliases are refused: no camera file needs them, and nested aliases make a small file
    expand without bound. ValueError with a one-line reason for anything else."""
    try:
        from ruamel.yaml import YAML
        from ruamel.yaml.error import MarkedYAMLError, YAMLError
        from ruamel.yaml.events import AliasEvent, DocumentEndEvent
    except ImportError:
        raise ValueError("reading a YAML camera file needs ruamel.yaml (pip install "
                         "ruamel.yaml), or give the camera as JSON") from None
    from ruamel.yaml.constructor import SafeConstructor

    class CameraConstructor(SafeConstructor):
        """The safe constructor, knowing OpenCV's matrix tags."""

    for tag in _OPENCV_TAGS:
        CameraConstructor.add_constructor(tag, _opencv_matrix)
    text = _OPENCV_HEADER.sub("", text, count=1)
    yaml = YAML(typ="safe", pure=True)
    yaml.Constructor = CameraConstructor
    try:
        for event in yaml.parse(text):
            if isinstance(event, AliasEvent):
                raise ValueError(f"line {event.start_mark.line + 1}: YAML aliases (*name) "
                                 "are not supported in camera files")
            if isinstance(event, DocumentEndEvent):
                break
        return next(iter(yaml.load_all(text)), None)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1} column {mark.column + 1}: " if mark else ""
        raise ValueError(f"not valid YAML: {where}{exc.problem or exc.context}") from None
    except YAMLError as exc:
        raise ValueError(f"not valid YAML: {str(exc).splitlines()[0]}") from None


def _opencv_matrix(constructor: Any, node: Any) -> dict[str, Any]:
    """An ``!!opencv-matrix``: its mapping (rows, cols, dt, data) as it stands."""
    return constructor.construct_mapping(node, deep=True)


def _dumps(value: object, indent: str = "") -> str:
    """JSON with one key, or one matrix row, a line: readable and diffable."""
    inner = indent + "  "
    if isinstance(value, dict) and value:
        body = ",\n".join(f"{inner}{json.dumps(k)}: {_dumps(v, inner)}" for k, v in value.items())
        return "{\n" + body + "\n" + indent + "}"
    if isinstance(value, list) and value and all(isinstance(v, list) for v in value):
        return "[\n" + ",\n".join(inner + json.dumps(v) for v in value) + "\n" + indent + "]"
    return json.dumps(value)

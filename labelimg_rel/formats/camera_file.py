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
from .common import read_file_bytes

# A camera file is a few dozen lines; a bigger one is not a camera (and a 200k-line YAML with an
# unclosed bracket kept the parser busy for a minute).
MAX_CAMERA_BYTES, MAX_CAMERA_LINES = 256 * 1024, 2000

MAX_NESTING = 16  # a camera file nests 2 or 3 levels of [...] / {...}
MAX_VALUES = 4096  # commas: a camera file holds a few dozen numbers
_QUOTED = re.compile(r'"(?:[^"\\\n]|\\.)*"|\'(?:[^\'\n]|\'\')*\'')
_COMMENTS = re.compile(r"(?:^|(?<=\s))#.*$", re.MULTILINE)
_BRACKETS = re.compile(r"[\[\]{}]")
_OPENCV_TAGS = ("tag:yaml.org,2002:opencv-matrix", "tag:yaml.org,2002:opencv-nd-matrix")
_OPENCV_HEADER = re.compile(r"^%YAML:\d+\.\d+[ \t]*$", re.MULTILINE)  # not a YAML directive


def read_camera_doc(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The top-level mapping of a camera file (JSON, or YAML: the first document)."""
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
        from ruamel.yaml.constructor import SafeConstructor
        from ruamel.yaml.error import MarkedYAMLError, YAMLError
    except ImportError:
        raise ValueError("reading a YAML camera file needs ruamel.yaml (pip install "
                         "ruamel.yaml), or give the camera as JSON") from None

    class CameraConstructor(SafeConstructor):
        """The safe constructor, knowing OpenCV's matrix tags."""

    for tag in _OPENCV_TAGS:
        CameraConstructor.add_constructor(tag, _opencv_matrix)
    text = _OPENCV_HEADER.sub("", text, count=1)
    _check_size(text)
    yaml = YAML(typ="safe", pure=True)
    yaml.Constructor = CameraConstructor
    try:
        node = next(iter(yaml.compose_all(text)), None)  # the first document only
        if node is None:
            return None
        _refuse_aliases(node)
        return yaml.constructor.construct_document(node)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1} column {mark.column + 1}: " if mark else ""
        raise ValueError(f"not valid YAML: {where}{exc.problem or exc.context}") from None
    except YAMLError as exc:
        raise ValueError(f"not valid YAML: {str(exc).splitlines()[0]}") from None


def _refuse_aliases(root: Any) -> None:
    """ValueError when a node of the document is reached twice (an anchor an alias repeats;
    the line is the anchor's)."""
    seen: set[int] = set()
    todo = [root]
    while todo:
        node = todo.pop()
        if id(node) in seen:
            raise ValueError(f"line {node.start_mark.line + 1}: a YAML anchor that an alias "
                             "repeats (&name, *name): not supported in camera files")
        seen.add(id(node))
        if isinstance(node.value, list):
            for item in node.value:
                todo.extend(item if isinstance(item, tuple) else (item,))


def _check_size(text: str) -> None:
    """ValueError for flow collections nested deeper, or holding more values, than any camera
    file (the YAML parser slows down quadratically with the depth: 50,000 '[' took minutes;
    it reads some 10,000 values a second)."""
    bare = _COMMENTS.sub("", _QUOTED.sub("", text))
    if bare.count(",") > MAX_VALUES:
        raise ValueError(f"more than {MAX_VALUES:,} values: not a camera file")
    depth = deepest = 0
    for mark in _BRACKETS.findall(bare):
        depth += 1 if mark in "[{" else -1
        deepest = max(deepest, depth)
        if deepest > MAX_NESTING:
            raise ValueError(f"brackets nested more than {MAX_NESTING} deep: not a camera file")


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

"""Another program writing a folder's label files: run as a real subprocess by the shared-folder
tests, so the window learns of the files only through the disk, as it would from a colleague's
window, a script or LabelImg.

    python outside_writer.py write FILE.xml IMAGE W H BOXES RELATIONS [LABEL]
    python outside_writer.py inplace FILE.xml IMAGE W H BOXES RELATIONS [LABEL]
    python outside_writer.py delete FILE
    python outside_writer.py race FILE.xml IMAGE W H SECONDS EVERY_MS BURST PAUSE_MS LOG

``write`` replaces atomically (temp file + rename, as most tools do); ``inplace`` rewrites the
file in place, as LabelImg does. ``race`` rewrites the file through our locked writer every
EVERY_MS for SECONDS, in bursts of BURST writes with PAUSE_MS between bursts (so a save finds
both a busy and a quiet file): version k holds one box labelled ``r<k>``; under the lock,
before each write, it appends to LOG what it is about to replace (the labels of that file), so
a test can tell whether a save of the window replaced a version it had never seen.
"""

from __future__ import annotations

import os
import sys
import time

from labelimg_rel.formats.voc import parse_voc, to_voc_bytes
from labelimg_rel.model import ImageAnnotation


def annotation(image: str, width: int, height: int, boxes: int, relations: int,
               label: str = "red container") -> ImageAnnotation:
    """``boxes`` boxes in a row and the first ``relations`` of the triples that agree with that
    layout (every ordered pair: "left of" or "right of"), so the review finds nothing."""
    ann = ImageAnnotation(filename=image, width=width, height=height)
    step = max(1, width // (boxes + 1))
    for i in range(boxes):
        x = 5 + i * step
        ann.add_box(label, (x, 10, x + max(4, step // 2), 60))
    triples = [(s, "left of" if s < o else "right of", o)
               for s in ann.boxes for o in ann.boxes if s != o]
    for s, p, o in triples[:relations]:
        ann.add_relation(s, p, o)
    return ann


def main(argv: list[str]) -> int:
    verb, path = argv[0], argv[1]
    if verb == "delete":
        os.unlink(path)
        return 0
    image, width, height = argv[2], int(argv[3]), int(argv[4])
    if verb in ("write", "inplace"):
        ann = annotation(image, width, height, int(argv[5]), int(argv[6]),
                         *(argv[7:8] or ["red container"]))
        data = to_voc_bytes(ann)
        if verb == "write":
            tmp = path + ".outside-tmp"
            with open(tmp, "wb") as fh:
                fh.write(data)
            os.replace(tmp, path)
        else:
            with open(path, "r+b" if os.path.exists(path) else "wb") as fh:
                fh.truncate(0)
                fh.write(data)
        return 0
    if verb == "race":
        from labelimg_rel.locked_write import UNCHECKED, replace_annotation

        seconds, every, burst = float(argv[5]), float(argv[6]) / 1000, int(argv[7])
        pause, log = float(argv[8]) / 1000, argv[9]
        end, k = time.monotonic() + seconds, 0
        with open(log, "a", encoding="utf-8") as out:
            while time.monotonic() < end:
                k += 1
                ann = annotation(image, width, height, 1, 0, f"r{k}")

                def replace(old: bytes | None, ann: ImageAnnotation = ann, k: int = k) -> bytes:
                    labels = [] if old is None else sorted(
                        b.label for b in parse_voc(old, path).boxes.values())
                    out.write(f"{k} {'|'.join(labels)}\n")
                    out.flush()
                    return to_voc_bytes(ann)

                replace_annotation(path, replace, UNCHECKED, "outside")
                time.sleep(pause if k % burst == 0 else every)
        return 0
    raise SystemExit(f"unknown verb {verb!r}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""The folder's labels as scoring a model reads them: boxes and relations, nothing else.

``eval`` reads every annotation file of the folder (10,000 and more). The export's reading of
a file (``load_batch(vg=True)``) also encodes its Visual Genome JSON text, which scoring never
uses and which cost about as much as the rest of the reading. Here a plain VOC file gives its
boxes and relations through the export's own check-and-read code (``vg_from_voc.plain_parts``),
and any other file (reference JSON, LabelImg YOLO, an unusual or faulty VOC layout) is read
exactly as the export reads it, then cut down to the same fields. A frame therefore scores the
same either way, and a file refused there is refused here with the same reason.
"""

from __future__ import annotations

from .dataset_listing import DatasetFiles
from .dataset_workers import Loaded, load_batch, worker_dataset
from .errors import AnnotationFileError
from .formats.common import read_file_bytes
from .formats.vg import VGRecord
from .formats.vg_from_voc import plain_parts
from .model import ImageAnnotation
from .sgg_eval_core import EvalRecord

__all__ = ["EvalRecord", "annotation_record", "eval_record", "load_eval_batch"]


def eval_record(rec: VGRecord) -> EvalRecord:
    """The fields of a VG record that scoring reads."""
    return EvalRecord(rec.width, rec.height, rec.labels, rec.boxes, rec.predicates, rec.pairs)


def _lean(loaded: Loaded) -> Loaded:
    rec, error, notes = loaded
    return (eval_record(rec) if isinstance(rec, VGRecord) else rec), error, notes


def load_eval_batch(names: list[str], dataset: DatasetFiles | None = None) -> list[Loaded]:
    """(EvalRecord or None, error or None, notes) per name, as ``load_batch(names, vg=True)``
    gives them cut down to EvalRecord; in a worker set up by init_worker_process, or with
    ``dataset`` here."""
    if dataset is None:
        dataset = worker_dataset()
    out: list[Loaded] = []
    for name in names:
        try:
            path = dataset.annotation_path(name)
            if path is None:
                out.append((None, None, ()))
                continue
            if path.lower().endswith(".xml"):
                parts = plain_parts(read_file_bytes(path), path)
                if parts is not None:
                    width, height, _verified, _robot, labels, boxes, rels = parts
                    out.append((EvalRecord(width, height, labels, boxes, [p for _s, p, _o in rels],
                                           [(s, o) for s, _p, o in rels]), None, ()))
                    continue
        except AnnotationFileError as exc:
            out.append((None, str(exc), ()))
            continue
        out.append(_lean(load_batch([name], vg=True, dataset=dataset)[0]))
    return out


def annotation_record(ann: ImageAnnotation) -> EvalRecord:
    """An annotation as the record its file would give (boxes and relations in its order)."""
    boxes = list(ann.boxes.values())
    row = {b.id: i for i, b in enumerate(boxes)}
    rels = list(ann.relations.values())
    return EvalRecord(ann.width, ann.height, [b.label for b in boxes],
                      [(b.xmin, b.ymin, b.xmax - b.xmin, b.ymax - b.ymin) for b in boxes],
                      [r.predicate for r in rels],
                      [(row[r.subject_id], row[r.object_id]) for r in rels])

"""Export a dataset folder to Visual Genome JSON (and optionally Scene-Graph-Benchmark files).

The export is written into a temporary folder beside OUT_DIR and renamed into place only when
complete, so a failed or cancelled export leaves no partial folder (and an older export whole).
"""

from __future__ import annotations

import gc
import json
import multiprocessing
import os
import shutil
import stat
import tempfile
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import partial
from typing import TypedDict

import numpy as np

from . import export_sgb
from .atomic import STALE_TMP_S, make_dirs, new_dir_mode, new_file_mode, refuse_read_only
from .camera import Camera
from .dataset import Dataset
from .dataset_workers import init_worker_process, load_batch, worker_initargs
from .errors import AnnotationFileError, RefusedError
from .export_sgb import next_image_id
from .folder_swap import recover_interrupted_swap, replace_folder
from .formats import sgg_h5
from .formats.fast_json import json_text
from .formats.vg import VG_FILES, VGRecord, build_vg, vg_record
from .model import LabelSet
from .pose_session import PoseSession
from .pose_track import PoseTrack
from .sync import DEFAULT_TOLERANCE_MS, sync_images

H5_NAME, DICTS_NAME = "VG-SGG-with-attri.h5", "VG-SGG-dicts-with-attri.json"
PARALLEL_MIN = 2000  # below this, starting worker processes costs more than it saves
PARALLEL_CHUNK = 250
PARALLEL_WORKERS = 5  # processes at most, this one included
SEQUENTIAL_CHUNK = 50


MANIFEST_NAME = "labelimg-rel-export.json"
# A test split by default: SGB evaluates on it (SGB_README.md names robot_VG_test).
DEFAULT_TEST_FRACTION = 0.2


def _contains(folder: str, path: str) -> bool:
    """True when ``path`` is ``folder`` or lies below it (both real paths)."""
    return path == folder or path.startswith(folder.rstrip(os.sep) + os.sep)


def read_manifest(out_dir: str) -> list[str] | None:
    """The file names a previous export listed in its manifest, or None when it has none."""
    try:
        with open(os.path.join(out_dir, MANIFEST_NAME), encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError):
        return None
    files = data.get("files") if isinstance(data, dict) else None
    if data.get("tool") != "labelimg-rel" or not isinstance(files, list) \
            or not all(isinstance(f, str) and os.path.basename(f) == f for f in files):
        return None
    return files


def check_output_dir(out_dir: str, inputs: list[str], overwrite: bool = False) -> str:
    """What writing an export to ``out_dir`` would do: "new" (missing or empty folder),
    "previous" (a folder holding only a previous export, replaced whole) or "merge" (only with
    ``overwrite``: our files are written into a foreign folder, nothing else in it touched).

    Raises RefusedError with a one-line reason for a folder that is, holds or lies inside an
    input (image dir, save dir, pose file) or holds files that are not a previous export.
    """
    real = os.path.realpath(out_dir)
    for item in inputs:
        inp = os.path.realpath(item)
        if _contains(real, inp) or (os.path.isdir(inp) and _contains(inp, real)):
            if not overwrite:
                where = "is" if real == inp else ("holds" if _contains(real, inp)
                                                  else "lies inside")
                raise RefusedError(out_dir, f"{where} the input {item}; choose a separate "
                                            "export folder")
            return "merge"
    if not os.path.lexists(out_dir):
        return "new"
    if not os.path.isdir(out_dir):
        raise RefusedError(out_dir, "exists and is not a folder")
    if os.path.ismount(real):
        raise RefusedError(out_dir, "is a mount point: an export is written beside its folder "
                                    "and renamed into place, which a mount point cannot be; "
                                    "export into a folder inside it (e.g. "
                                    f"{os.path.join(out_dir, 'vg')})")
    try:
        present = set(os.listdir(out_dir))
    except OSError as exc:
        raise AnnotationFileError(out_dir, f"cannot read: {exc.strerror or exc}") from exc
    if not present:
        return "new"
    listed = read_manifest(out_dir)
    if listed is not None and present <= set(listed) | {MANIFEST_NAME}:
        return "previous"
    if overwrite:
        return "merge"
    what = "holds files that a previous export did not write" if listed is not None \
        else "is not empty and holds no previous export"
    raise RefusedError(out_dir, f"{what}; choose an empty folder")


class ExportCancelled(Exception):
    """The user cancelled; nothing was written."""


@dataclass
class ExportOptions:
    only_verified: bool = False
    include_unlabelled: bool = False
    sgg: bool = False
    test_fraction: float = DEFAULT_TEST_FRACTION
    seed: int = 0
    poses: PoseTrack | None = None
    tolerance_ms: float = DEFAULT_TOLERANCE_MS
    offset_ms: float = 0.0
    interpolate: bool = False
    max_gap_ms: float | None = None  # interpolation bridges gaps up to this (None: track default)
    camera: Camera | None = None  # projects robot positions to ``robot_pixel``
    sgg_jpeg: bool = False  # convert non-JPEG frames for SGB's images/ (else placed as they are)


class PoseFields(TypedDict, total=False):
    """The ExportOptions fields a pose session sets."""

    poses: PoseTrack
    tolerance_ms: float
    offset_ms: float
    interpolate: bool
    max_gap_ms: float | None


def pose_options(session: PoseSession | None) -> PoseFields:
    """ExportOptions fields from a pose session: the sync the user sees is the one exported."""
    if session is None or session.track is None:
        return {}
    return {"poses": session.track, "tolerance_ms": session.tolerance_ms,
            "offset_ms": session.offset_ms, "interpolate": session.interpolate,
            "max_gap_ms": session.max_gap_ms}


@dataclass
class ExportSummary:
    out_dir: str
    images: int = 0
    boxes: int = 0
    relations: int = 0
    skipped: list[str] = field(default_factory=list)  # problems: unreadable, no size, ...
    excluded_unverified: int = 0
    excluded_unlabelled: int = 0
    unverified_reference: int = 0  # of excluded_unverified: reference JSON files (no flag there)
    label_to_idx: dict[str, int] = field(default_factory=dict)
    predicate_to_idx: dict[str, int] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)  # what the user should know, not problems
    duplicates: int = 0  # repeated identical relations, exported once (each in notes)


Progress = Callable[[int, int], bool]  # (done, total) -> keep going?


def _load_sequential(dataset: Dataset, names: list[str]):  # noqa: ANN202 - generator
    for start in range(0, len(names), SEQUENTIAL_CHUNK):  # small chunks: cancel stays prompt
        yield from load_batch(names[start:start + SEQUENTIAL_CHUNK], vg=True, dataset=dataset)


def _load_parallel(dataset: Dataset, names: list[str]):  # noqa: ANN202 - generator
    """The same results in the same order, read by worker processes and by this one: while
    the next chunk in order is not back, this process reads the last chunk not yet handed to
    a worker. So no core idles while the workers start (spawn imports the package afresh),
    and there is one worker fewer than cores. Chunks are handed out a few at a time, so
    nothing queued ever needs cancelling."""
    chunks = [names[s:s + PARALLEL_CHUNK] for s in range(0, len(names), PARALLEL_CHUNK)]
    workers = max(1, min(PARALLEL_WORKERS, os.cpu_count() or 1) - 1)
    pool = ProcessPoolExecutor(max_workers=workers,
                               mp_context=multiprocessing.get_context("spawn"),
                               initializer=init_worker_process,
                               initargs=worker_initargs(dataset, None))
    load = partial(load_batch, vg=True)
    front, back = 0, len(chunks)  # chunks[:front] handed out, chunks[back:] read here
    futures: dict[int, Future] = {}
    stolen: dict[int, list] = {}
    try:
        for i in range(len(chunks)):
            while front < back and len(futures) < 2 * workers + 1:
                futures[front] = pool.submit(load, chunks[front])
                front += 1
            if i in stolen:
                yield from stolen.pop(i)
                continue
            future = futures.pop(i)
            while front < back and not future.done():
                back -= 1
                stolen[back] = load_batch(chunks[back], vg=True, dataset=dataset)
            yield from future.result()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def _loaded(dataset: Dataset):  # noqa: ANN202 - generator of (record, error)
    names = dataset.images
    done = 0
    if len(names) >= PARALLEL_MIN and (os.cpu_count() or 1) > 1:
        try:
            for result in _load_parallel(dataset, names):
                done += 1
                yield result
            return
        except (OSError, BrokenProcessPool):
            pass  # no worker process: read the rest here
    yield from _load_sequential(dataset, names[done:])


def _collect(dataset: Dataset, out_dir: str, opts: ExportOptions, summary: ExportSummary,
             progress: Progress | None) -> Iterator[tuple[int, str, str, VGRecord]]:
    """The images to export, yielded as they are read, so building the VG lists overlaps the
    reading in the worker processes."""
    positions = None
    if opts.poses is not None:
        positions, _ = sync_images(dataset.images, opts.poses, None, opts.tolerance_ms,
                                   opts.offset_ms, opts.interpolate, opts.max_gap_ms)
    total = len(dataset.images)
    exported = image_id = 0
    # Relative paths from one relpath of the folder (relpath per image is costly).
    image_url = os.path.relpath(os.path.abspath(dataset.image_dir), out_dir).replace(os.sep, "/")
    loaded = _loaded(dataset)
    try:
        for i, (name, (rec, error, notes)) in enumerate(zip(dataset.images, loaded,
                                                             strict=True)):
            if progress is not None and i % 50 == 0 and not progress(i, total):
                raise ExportCancelled()
            if notes:
                summary.notes.extend(notes)
                summary.duplicates += sum("kept once" in n for n in notes)
            try:
                if error is not None:
                    raise AnnotationFileError(name, error)
                if rec is None:  # no file: never verified, so --only-verified leaves it out
                    if not opts.include_unlabelled or opts.only_verified:
                        summary.excluded_unlabelled += 1
                        continue
                    rec = vg_record(dataset.new_annotation(name), [])
            except AnnotationFileError as exc:
                summary.skipped.append(error or str(exc))
                continue
            if opts.only_verified and not rec.verified:
                summary.excluded_unverified += 1
                path = dataset.annotation_path(name)
                if path is not None and path.lower().endswith(".json"):
                    summary.unverified_reference += 1
                continue
            if opts.sgg and opts.sgg_jpeg and not export_sgb.is_jpeg_name(name):
                try:
                    export_sgb.check_convertible(dataset.image_path(name))
                except AnnotationFileError as exc:
                    summary.skipped.append(str(exc))
                    continue
            if rec.robot is None and positions is not None and opts.poses is not None:
                pos = positions.position(i, opts.poses.frame_id)
                if pos is not None:
                    rec = rec._replace(robot=(pos.x, pos.y, pos.z, pos.stamp_ns))
            exported += 1
            image_id = next_image_id(image_id)
            yield image_id, name, name if image_url == "." else f"{image_url}/{name}", rec
    finally:
        loaded.close()  # stops the worker processes on cancel or error
    if progress is not None and not progress(total, total):
        raise ExportCancelled()


def _projector(camera: Camera):  # noqa: ANN202 - xyz -> [u, v] or None
    def project(xyz: tuple[float, float, float]) -> list[float] | None:
        uv = camera.project(np.array([xyz], dtype=np.float64))[0]
        return [round(float(uv[0]), 2), round(float(uv[1]), 2)] if np.isfinite(uv).all() \
            else None
    return project


@contextmanager
def _collector_paused() -> Iterator[None]:
    """No garbage collection during an export: its records hold ~20 containers per image
    and no reference cycles, and the collector's passes over them cost ~5% of the export."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def export_inputs(dataset: Dataset, opts: ExportOptions) -> list[str]:
    """The paths an export reads and so must never write into."""
    inputs = [dataset.image_dir, dataset.save_dir]
    source = getattr(opts.poses, "source", None) if opts.poses is not None else None
    if source:
        inputs.append(source)
    return inputs


def export_vg(dataset: Dataset, out_dir: str, labels: LabelSet,
              opts: ExportOptions | None = None, progress: Progress | None = None,
              overwrite: bool = False) -> ExportSummary:
    """Write the export; refuses (RefusedError) an output folder that ``check_output_dir``
    refuses, before reading anything."""
    with _collector_paused():  # resumed once the export's records are freed
        return _export_vg(dataset, out_dir, labels, opts or ExportOptions(), progress,
                          overwrite)


def _export_vg(dataset: Dataset, out_dir: str, labels: LabelSet, opts: ExportOptions,
               progress: Progress | None, overwrite: bool) -> ExportSummary:
    out_dir = os.path.abspath(out_dir)
    _sweep_stale_folders(os.path.dirname(out_dir), os.path.basename(out_dir))
    recovered = recover_interrupted_swap(out_dir, lambda folder: read_manifest(folder) is not None)
    mode = check_output_dir(out_dir, export_inputs(dataset, opts), overwrite)
    summary = ExportSummary(out_dir)
    if recovered is not None:
        summary.notes.append(f"{out_dir} was missing after an interrupted replacement; the "
                             f"previous export was restored from {os.path.basename(recovered)}")
    vg = build_vg(_collect(dataset, out_dir, opts, summary, progress),
                  _projector(opts.camera) if opts.camera is not None else None)
    seen_labels, seen_preds = vg.labels(), vg.predicates()
    summary.label_to_idx = sgg_h5.index_map(labels.classes, seen_labels)
    summary.predicate_to_idx = sgg_h5.index_map(labels.predicates, seen_preds)
    summary.images = len(vg.image_data)
    summary.boxes, summary.relations = len(seen_labels), len(seen_preds)
    parent = os.path.dirname(out_dir)
    make_dirs(parent)
    try:
        tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(out_dir)}.partial-", dir=parent)
    except OSError as exc:
        raise AnnotationFileError(out_dir, f"cannot write: {exc.strerror or exc}") from exc
    try:
        os.chmod(tmp, new_dir_mode())  # mkdtemp makes it 0700: teammates could not read it
        files = vg.files()
        written = list(files)
        for name, text in files.items():
            _write_text(os.path.join(tmp, name), text)
        if opts.sgg:
            split = sgg_h5.make_split(summary.images, opts.test_fraction, opts.seed)
            arrays = sgg_h5.sgg_arrays(vg, summary.label_to_idx, summary.predicate_to_idx, split)
            sgg_h5.write_h5(os.path.join(tmp, H5_NAME), arrays)
            os.chmod(os.path.join(tmp, H5_NAME), new_file_mode())
            _write_json(os.path.join(tmp, DICTS_NAME),
                        sgg_h5.sgg_dicts(vg, summary.label_to_idx, summary.predicate_to_idx))
            counts, warnings = export_sgb.write_images(
                os.path.join(tmp, export_sgb.IMAGES_DIR),
                [(d["image_id"], dataset.image_path(d["file_name"]))
                 for d in vg.image_data], opts.sgg_jpeg)
            n_test = int((split == sgg_h5.SPLIT_TEST).sum())
            with open(os.path.join(tmp, export_sgb.NOTE_NAME), "w", encoding="utf-8") as fh:
                fh.write(export_sgb.note_text(out_dir, summary.images - n_test, n_test))
            written += [H5_NAME, DICTS_NAME, export_sgb.IMAGES_DIR, export_sgb.NOTE_NAME]
            summary.notes.append(f"{export_sgb.IMAGES_DIR}/: {export_sgb.describe(counts)}; see "
                                 f"{export_sgb.NOTE_NAME} for the SGB settings")
            summary.notes.extend(warnings)
        _write_json(os.path.join(tmp, MANIFEST_NAME), _manifest(dataset, written))
        if progress is not None and not progress(len(dataset.images), len(dataset.images)):
            raise ExportCancelled()
        if mode == "merge":
            _merge_into(tmp, out_dir, written + [MANIFEST_NAME])
        else:
            _swap_into_place(tmp, out_dir)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise AnnotationFileError(out_dir, f"export failed: {exc.strerror or exc}; nothing "
                                           "written (free some space or choose another "
                                           "folder)") from exc
    except AnnotationFileError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        if not _contains(tmp, os.path.abspath(exc.path)):
            raise
        raise AnnotationFileError(out_dir, f"export failed writing "
                                           f"{os.path.relpath(exc.path, tmp)}: {exc.reason}; "
                                           "nothing written (free some space or choose "
                                           "another folder)") from exc
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return summary


def _sweep_stale_folders(parent: str, base: str) -> None:
    """Remove ``.OUT.partial-*`` / ``.OUT.old-*`` folders that a killed export left, when they
    are older than a minute and hold nothing but export files."""
    ours = set(VG_FILES) | {H5_NAME, DICTS_NAME, MANIFEST_NAME, export_sgb.NOTE_NAME,
                            export_sgb.IMAGES_DIR}
    try:
        with os.scandir(parent) as it:
            stale = [e.path for e in it if e.name.startswith((f".{base}.partial-",
                                                              f".{base}.old-"))
                     and e.is_dir(follow_symlinks=False)
                     and time.time() - e.stat(follow_symlinks=False).st_mtime > STALE_TMP_S]
    except OSError:
        return
    for folder in stale:
        try:
            names = os.listdir(folder)
            if set(names) <= ours:
                for name in names:
                    _remove_own(os.path.join(folder, name))
                os.rmdir(folder)
        except OSError:
            continue


def _manifest(dataset: Dataset, files: list[str]) -> dict[str, object]:
    return {"tool": "labelimg-rel", "files": sorted(files),
            "image_dir": os.path.abspath(dataset.image_dir),
            "save_dir": os.path.abspath(dataset.save_dir)}


def _write_json(path: str, data: object) -> None:
    _write_text(path, json_text(data))


def _write_text(path: str, text: str) -> None:
    with open(path, "wb") as fh:
        fh.write(text.encode("utf-8"))
        fh.flush()
        os.fsync(fh.fileno())


def _swap_into_place(tmp: str, out_dir: str) -> None:
    """Replace out_dir (missing, empty or a previous export) by tmp, atomically where the
    platform allows (see folder_swap). The old folder is emptied file by file afterwards: only
    the names its manifest listed are removed, so a file that appeared meanwhile survives (in
    the hidden folder)."""
    if os.path.exists(out_dir):
        os.chmod(tmp, stat.S_IMODE(os.stat(out_dir).st_mode))  # keep the folder's mode
    old = replace_folder(tmp, out_dir)
    if old is not None:
        for name in (read_manifest(old) or []) + [MANIFEST_NAME]:
            _remove_own(os.path.join(old, name))
        try:
            os.rmdir(old)
        except OSError:
            pass  # something we did not write is in it: leave it for the user


def _remove_own(path: str) -> None:
    """Remove an export file, or the images/ folder's links named ``<image_id>.<ext>``."""
    try:
        if os.path.isdir(path) and not os.path.islink(path):
            for name in os.listdir(path):
                if name.split(".", 1)[0].isdigit():
                    os.unlink(os.path.join(path, name))
            os.rmdir(path)
        else:
            os.unlink(path)
    except OSError:
        pass


def _merge_into(tmp: str, out_dir: str, names: list[str]) -> None:
    """--overwrite into a foreign folder: each export file replaces its namesake atomically;
    every other file stays as it was."""
    make_dirs(out_dir)
    if export_sgb.IMAGES_DIR in names and os.path.lexists(os.path.join(out_dir,
                                                                      export_sgb.IMAGES_DIR)):
        raise RefusedError(out_dir, f"already holds an {export_sgb.IMAGES_DIR}/ folder; export "
                                    "to an empty folder")
    for name in names:
        if name != export_sgb.IMAGES_DIR:
            refuse_read_only(os.path.join(out_dir, name))
    if read_manifest(out_dir) is not None:  # a kill mid-way must not leave it vouching for a
        os.unlink(os.path.join(out_dir, MANIFEST_NAME))  # mix of old and new files
    for name in names:  # the manifest comes last: present means every file is this export's
        os.replace(os.path.join(tmp, name), os.path.join(out_dir, name))
    os.rmdir(tmp)

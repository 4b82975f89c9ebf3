"""The Scene-Graph-Benchmark drop-in part of ``export vg --sgg``: ``images/<image_id>.jpg`` and a
note of the settings a small custom dataset needs.

Facts about SGB's VG loader (``maskrcnn_benchmark/data/datasets/visual_genome.py``) this follows:
it finds each image as ``<img_dir>/<image_id>.jpg``; it silently drops the ids 1592, 1722, 4616
and 4617 (corrupt in the original VG), which would shift every later image against its h5 row,
so our image ids skip them; it asserts the original VG image count (108073), the one line a
custom dataset must relax; it takes ``num_val_im`` (default 5000) validation images from the front
of the train split, which leaves a small dataset no training images; and with
``REQUIRE_BOX_OVERLAP`` it drops training images whose boxes do not overlap.
"""

from __future__ import annotations

import errno
import io
import os
import shutil

from .atomic import atomic_write_bytes, new_file_mode
from .images import open_image

SGB_DROPPED_IDS = frozenset({1592, 1722, 4616, 4617})
IMAGES_DIR = "images"
NOTE_NAME = "SGB_README.md"
# SGB's DatasetCatalog.get routes a name to its VG loader only when it contains upper-case "VG"
# (and neither "coco" nor "voc"), then splits "<entry>_<train|val|test>" at the last "_".
CATALOG_NAME = "robot_VG"


def next_image_id(previous: int) -> int:
    """The next VG image id after ``previous``, skipping the ids SGB's loader drops."""
    image_id = previous + 1
    while image_id in SGB_DROPPED_IDS:
        image_id += 1
    return image_id


def is_jpeg_name(path: str) -> bool:
    return os.path.splitext(path)[1].lower() in (".jpg", ".jpeg")


def check_convertible(src: str) -> None:
    """AnnotationFileError naming ``src`` when ``--sgg-jpeg`` could not convert it: checked
    while the export is read, so such an image is skipped and listed like any unreadable one
    (the h5 rows and the image ids are assigned after)."""
    with open_image(src) as img:
        img.load()


def place_image(src: str, dst: str) -> str:
    """Put ``src`` at ``dst`` without copying where possible: "link", "symlink" or "copy"."""
    try:
        os.link(src, dst)
        return "link"
    except OSError as exc:
        if exc.errno not in (errno.EXDEV, errno.EPERM, errno.EMLINK, errno.ENOTSUP,
                             errno.EACCES):
            raise
    try:
        os.symlink(os.path.abspath(src), dst)
        return "symlink"
    except OSError:
        shutil.copyfile(src, dst)
        os.chmod(dst, new_file_mode())
        return "copy"


def write_images(folder: str, images: list[tuple[int, str]], convert: bool) -> tuple[
        dict[str, int], list[str]]:
    """``images/<id>.jpg`` for every (image id, source path); JPEGs are placed as they are,
    other formats converted to JPEG only when ``convert`` (else placed under their own
    extension, which SGB will not find: listed as a warning)."""
    os.makedirs(folder, exist_ok=True)
    counts: dict[str, int] = {}
    warnings: list[str] = []
    for image_id, src in images:
        ext = os.path.splitext(src)[1].lower()
        if ext in (".jpg", ".jpeg"):
            how = place_image(src, os.path.join(folder, f"{image_id}.jpg"))
        elif convert:
            with open_image(src) as img:
                rgb = img.convert("RGB")
            jpeg = io.BytesIO()  # Pillow's own file writes ignored a full disk (a cut JPEG)
            rgb.save(jpeg, "JPEG", quality=95)
            atomic_write_bytes(os.path.join(folder, f"{image_id}.jpg"), jpeg.getvalue())
            how = "converted"
        else:
            how = place_image(src, os.path.join(folder, f"{image_id}{ext}"))
            warnings.append(f"{os.path.basename(src)} placed as {image_id}{ext}: SGB reads only "
                            ".jpg (use --sgg-jpeg to convert)")
        counts[how] = counts.get(how, 0) + 1
    return counts, warnings


def describe(counts: dict[str, int]) -> str:
    words = {"link": "hard-linked", "symlink": "symlinked", "copy": "copied",
             "converted": "converted to JPEG"}
    return ", ".join(f"{counts[how]} {words[how]}" for how in words if how in counts)


def note_text(out_dir: str, n_train: int, n_test: int) -> str:
    """The settings SGB needs for this export, with absolute paths."""
    val = max(1, n_train // 10) if n_train > 1 else 0
    out = os.path.abspath(out_dir)
    name = CATALOG_NAME
    train = f"`DATASETS.TRAIN \"('{name}_train',)\"`"
    val_set = f"`DATASETS.VAL \"('{name}_val',)\"`"
    if n_test:
        test = f"{train}, {val_set}\n   and `DATASETS.TEST \"('{name}_test',)\"`"
        no_test = ""
    else:
        test = f"{train} and {val_set}"
        no_test = ("\n   This export has no test split (`--test-fraction 0` or too few "
                   "images): export again\n   with `--test-fraction 0.2` (the default) to "
                   f"evaluate on `{name}_test`.")
    return f"""# Training Scene-Graph-Benchmark on this export

Written by `labelimg-rel export vg --sgg`: {n_train} train and {n_test} test images.

1. In `maskrcnn_benchmark/config/paths_catalog.py` add to `DatasetCatalog.DATASETS`:

       "{name}": {{
           "img_dir": "{out}/{IMAGES_DIR}",
           "roidb_file": "{out}/VG-SGG-with-attri.h5",
           "dict_file": "{out}/VG-SGG-dicts-with-attri.json",
           "image_file": "{out}/image_data.json",
       }},

   and train with {test}.
   `DatasetCatalog.get` sends only names containing upper-case "VG" to the VG loader and
   splits them at the last "_" into this entry and the split.{no_test}
2. In `maskrcnn_benchmark/data/datasets/visual_genome.py`, `load_image_filenames` asserts the
   original VG size (`assert len(fns) == 108073`, twice): remove or relax both lines.
3. The validation images are the first `num_val_im` (default 5000) of the train split, so a
   train split of {n_train} images would keep none to train on. The catalog does not pass it:
   edit the default `num_val_im=5000` of `VGDataset.__init__` in the same `visual_genome.py`
   to about {val}.
4. For SGDet training with few overlapping boxes add
   `MODEL.ROI_RELATION_HEAD.REQUIRE_BOX_OVERLAP False`, or images whose boxes do not overlap
   are dropped from training.

Image ids skip 1592, 1722, 4616 and 4617: SGB's loader drops those names as corrupt originals.
`{IMAGES_DIR}/` holds hard links (or symlinks, or copies) of the frames: editing one in place
edits the original too.
"""

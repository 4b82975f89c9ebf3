"""Drive the real main window offscreen on an N-image feeding dataset; print one JSON line.

python benchmarks/bench_gui.py [--images N] [--frames photo|synthetic] [--no-labelimg]

Frames: ``photo`` (default, N=1,000) are 1920x1080 JPEGs like camera frames (the feeding scene
under texture and sensor noise, 600-900 KB each, every file distinct), which decode about as
slowly as real photos; ``synthetic`` (N=20,000) are hard links to a few flat drawings (a few
ms to decode: it measures scale, not decoding). Two thirds of the frames have a VOC file with 4
boxes and 12 relations. The folder is kept under --dir between runs.

Every file is read once before timing, so the OS page cache serves both tools alike: the image
figures measure decoding and drawing, not the disk. A switch is timed from the key (or the call
it makes) until the canvas has been painted with the new image. While waiting, the harness
blocks in the event loop as an application does (it never spins: that would take CPU from the
threads that decode), and a cold switch or a jump starts with an empty cache and nothing
decoding (settle() waits until no decode is queued, running or undelivered).

Figures: open_dir_s (until the first image's pixels are shown), status_scan_s, review_scan_s
(when the last file's review arrived); cold_switch_ms (D with an empty cache and no decode in
flight), jump_ms (a file-list click on a far image, also cold), prefetched_switch_ms (D once
the neighbours are cached), held_key (D at 30 Hz for --hold-seconds: median and worst time
from each key to the painted frame it asked for, or a later one), startup_s (a fresh process
on the folder until its first image is painted), save_ms, paint_ms (300 boxes and 3,000
arrows), rss_mb. Where the window asks for previews (a scaled first decode), ``no_preview``
repeats the image figures with previews off.

If LabelImg 1.8.6 is importable (a benchmark-only install: pip install labelImg==1.8.6), the
same files are opened in it in this run and the ratios (ours / LabelImg) are printed too.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from gui_dense import measure_dense
from PyQt5.QtCore import QCoreApplication, QEvent, QEventLoop, QObject, QSettings, Qt, QTimer
from PyQt5.QtGui import QKeyEvent
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QWidget

from labelimg_rel.demo import _draw_frame, demo_camera
from labelimg_rel.formats.voc import to_voc_bytes
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.spatial import all_pair_relations

W, H = 1920, 1080
SWITCHES = 30
HOLD_HZ = 30.0
CLASSES = "red container\norange container\nyellow container\nrobot manipulator\n"
NOISE_ROWS, NOISE_COLS = 1024, 64  # noise pool offsets: (i % rows, i // rows) is unique per file
DEFAULT_SWITCH_INTERVAL = sys.getswitchinterval()


def _name(i: int) -> str:
    return f"{1650000000000000000 + i * 200_000_000}.jpg"


def _write_label(labels: str, name: str, drawn: list, i: int) -> None:
    if i % 3 == 2:
        return
    ann = ImageAnnotation(filename=name, width=W, height=H, verified=i % 6 == 0)
    for label, rect in drawn:
        ann.add_box(label, rect)
    for s, p, o in all_pair_relations(list(ann.boxes.values())):
        ann.add_relation(s, p, o)
    with open(os.path.join(labels, name[:-4] + ".xml"), "wb") as fh:
        fh.write(to_voc_bytes(ann))


def generate(root: str, n: int, frames: str = "photo") -> tuple[str, str]:
    """The dataset under ``root`` (made once; a marker says it is complete)."""
    images, labels = os.path.join(root, "images"), os.path.join(root, "labels")
    marker = os.path.join(root, f".complete-{n}")
    if os.path.exists(marker):
        return images, labels
    os.makedirs(images, exist_ok=True)
    os.makedirs(labels, exist_ok=True)
    rng = random.Random(1)
    drawings = [_draw_frame(rng, k * 0.7, W, H, demo_camera(W, H)) for k in range(6)]
    if frames == "synthetic":
        paths = []
        for k, (img, _drawn) in enumerate(drawings):
            paths.append(os.path.join(root, f"frame{k}.jpg"))
            img.save(paths[-1], quality=90)
        for i in range(n):
            target = os.path.join(images, _name(i))
            if not os.path.exists(target):
                os.link(paths[i % len(paths)], target)
            _write_label(labels, _name(i), drawings[i % len(drawings)][1], i)
    else:
        _photos(images, labels, n, drawings)
    open(marker, "w").close()
    return images, labels


def _photos(images: str, labels: str, n: int, drawings: list) -> None:
    """Camera-like frames: the drawing under a smooth texture and sensor noise; each file gets
    its own noise window, so no two files are alike (not hard links, as on a real disk)."""
    import numpy as np
    from PIL import Image

    gen = np.random.default_rng(1)
    coarse = Image.fromarray(gen.integers(0, 255, (H // 24 + 4, W // 24 + 4, 3), dtype=np.uint8))
    fine = Image.fromarray(gen.integers(0, 255, (H // 4 + 4, W // 4 + 4, 3), dtype=np.uint8))
    size = (W + 48, H + 48)
    texture = (np.asarray(coarse.resize(size, Image.BICUBIC), dtype=np.int16) * 3 // 4
               + np.asarray(fine.resize(size, Image.BILINEAR), dtype=np.int16) // 4) * 3 // 8
    noise = gen.integers(-12, 13, (H + NOISE_ROWS, W + NOISE_COLS, 3), dtype=np.int16)
    bases = [np.asarray(img.convert("RGB"), dtype=np.int16) * 5 // 8 for img, _ in drawings]
    rng = random.Random(2)
    for i in range(n):
        name = _name(i)
        ox, oy = rng.randrange(48), rng.randrange(48)
        ny, nx = i % NOISE_ROWS, (i // NOISE_ROWS) % NOISE_COLS
        pixels = bases[i % len(bases)] + texture[oy:oy + H, ox:ox + W] \
            + noise[ny:ny + H, nx:nx + W]
        Image.fromarray(np.clip(pixels, 0, 255).astype(np.uint8)).save(
            os.path.join(images, name), "JPEG", quality=92)
        _write_label(labels, name, drawings[i % len(drawings)][1], i)


def warm_page_cache(images: str) -> float:
    """Read every file once, so neither tool is timed on the disk; returns the mean KB."""
    total = 0
    names = os.listdir(images)
    for name in names:
        with open(os.path.join(images, name), "rb") as fh:
            total += len(fh.read())
    return total / max(1, len(names)) / 1024


def wait(predicate, timeout: float = 120.0) -> float:  # noqa: ANN001
    start = time.perf_counter()
    while not predicate():
        QCoreApplication.processEvents()
        if time.perf_counter() - start > timeout:
            raise TimeoutError
        time.sleep(0.0002)
    return time.perf_counter() - start


class PaintProbe(QObject):
    """Tells when ``widget`` has painted after ``arm()``: the time the event loop returns from
    the first Paint event since (both tools are timed the same way)."""

    def __init__(self, widget: QWidget) -> None:
        super().__init__(widget)
        self.armed = False
        self.saw_paint = False
        self.token: object = None
        self.on_paint = None  # called once the event loop is back from the armed paint
        widget.installEventFilter(self)

    def arm(self, token: object = None) -> None:
        self.armed, self.saw_paint, self.token = True, False, token

    def eventFilter(self, obj: QObject, event: QEvent) -> bool:  # noqa: N802
        if self.armed and event.type() == QEvent.Paint:
            self.saw_paint = True
            if self.on_paint is not None:
                QTimer.singleShot(0, self.on_paint)
        return False

    def disarm(self) -> None:
        self.armed = False

    def painted(self) -> bool:
        """After processEvents: True (and disarmed) once the armed paint has happened."""
        if self.armed and self.saw_paint:
            self.armed = False
            return True
        return False


def until_painted(probe: PaintProbe, timeout: float = 60.0) -> float:
    """Run the event loop until the probe's paint, then the time (perf_counter). The loop
    blocks between events, as the application's own loop does: a harness spinning on
    processEvents would take a tenth of a core from the threads decoding the image."""
    start = time.perf_counter()
    guard = QTimer()  # wakes the blocked loop now and then, so the timeout is noticed
    guard.start(50)
    while not probe.painted():
        if time.perf_counter() - start > timeout:
            raise TimeoutError
        QCoreApplication.processEvents(QEventLoop.AllEvents | QEventLoop.WaitForMoreEvents)
    return time.perf_counter()


def hold_key(send_key, probe: PaintProbe, keys: int) -> dict[str, float]:  # noqa: ANN001
    """A held key at HOLD_HZ, as the window system delivers one: each press is due at its
    slot, and the presses that came due while the tool was busy wait in its event queue
    (``send_key(k, repeat)`` posts one; all presses after the first are auto-repeats) and are
    read together when it gets back to its loop. A key's latency runs from its slot to the
    paint of its frame or a later one; the probe's token is the index of the key shown."""
    period = 1.0 / HOLD_HZ
    latencies: list[float] = []
    waiting: list[tuple[int, float]] = []  # (key index, due time)
    frames = 0  # paints that showed the frame of a key waiting (or a later one)
    start = time.perf_counter()
    k = 0
    deadline = start + keys * period + 5.0
    # Between events the loop blocks, as the application's own does (spinning would take CPU
    # from the threads decoding ahead); a precise timer wakes it when the next key is due.
    tick = QTimer()
    tick.setTimerType(Qt.PreciseTimer)
    tick.setSingleShot(True)
    while (k < keys or waiting) and time.perf_counter() < deadline:
        now = time.perf_counter()
        while k < keys and now >= start + k * period:
            waiting.append((k, start + k * period))
            send_key(k, k > 0)
            k += 1
        if k < keys and not tick.isActive():
            due = start + k * period - time.perf_counter()
            tick.start(max(0, math.ceil(due * 1000)))
        elif k >= keys and not tick.isActive():
            tick.start(50)  # wake now and then for the deadline
        QCoreApplication.processEvents(QEventLoop.AllEvents | QEventLoop.WaitForMoreEvents)
        if probe.painted() and probe.token is not None:
            done = time.perf_counter()
            shown = int(probe.token)
            resolved = [(done - due) * 1e3 for idx, due in waiting if idx <= shown]
            frames += bool(resolved)
            latencies += resolved
            waiting = [(idx, due) for idx, due in waiting if idx > shown]
    # Keys whose frame never came by the deadline count with what they had waited so far (a
    # lower bound): leaving them out made the worst tool look better than it was.
    end = time.perf_counter()
    latencies += [(end - due) * 1e3 for _idx, due in waiting]
    if not latencies:
        return {"keys": keys, "median_ms": float("nan"), "worst_ms": float("nan")}
    return {"keys": keys, "frames_painted": frames, "keys_never_shown": len(waiting),
            "median_ms": round(statistics.median(latencies), 1),
            "worst_ms": round(max(latencies), 1)}


def queue_key(widget: QWidget, repeat: bool, release: bool = False) -> None:
    """A D press (or, ``release``, the key let go) waiting in ``widget``'s event queue, as the
    window system leaves one; Qt sends a press through the shortcuts (each tool's D is one)
    when the loop reads it."""
    kind = QEvent.KeyRelease if release else QEvent.KeyPress
    QApplication.postEvent(widget, QKeyEvent(kind, Qt.Key_D, Qt.NoModifier, "d", repeat))


def let_go(widget: QWidget) -> None:
    queue_key(widget, False, release=True)
    QCoreApplication.processEvents()


def rss_mb() -> float:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def heavy_annotation() -> ImageAnnotation:
    rng = random.Random(2)
    ann = ImageAnnotation(filename="heavy.jpg", width=W, height=H)
    for _ in range(300):
        x, y = rng.randint(0, W - 80), rng.randint(0, H - 60)
        ann.add_box("red container", (x, y, x + rng.randint(20, 80), y + rng.randint(20, 60)))
    ids = list(ann.boxes)
    while len(ann.relations) < 3000:
        s, o = rng.sample(ids, 2)
        if ann.find_relation(s, "left of", o) is None:
            ann.add_relation(s, "left of", o)
    return ann


def jump_targets(n: int, count: int, seed: int) -> list[int]:
    """Far images (at least 10 apart from the one before), none visited twice."""
    rng = random.Random(seed)
    out: list[int] = []
    pool = list(range(n))
    rng.shuffle(pool)
    for i in pool:
        if len(out) == count:
            break
        if not out or abs(i - out[-1]) >= min(10, n // 3):
            out.append(i)
    return out


def ensure_active(window: QWidget) -> None:
    for _ in range(400):
        if QApplication.activeWindow() is window:
            return
        window.activateWindow()
        QTest.qWait(5)


# ---- ours ---------------------------------------------------------------------------------
def _image_figures(window, probe: PaintProbe, key_of: dict, hold_keys: int,  # noqa: ANN001
                   seed: int, switches: int = SWITCHES) -> dict[str, object]:
    """Cold switches, far jumps and a held D on the open window (the same way each pass)."""
    names = window.dataset.images
    loader = window.loader
    sharp_probe = PaintProbe(window.view.viewport())
    wanted: dict[str, object] = {"name": None}

    def full_image(name: str, _image: object, full: bool) -> None:
        # After the window's own slot has put the full image on the canvas: its next paint
        # is the sharp frame (a preview, when one came first, was not).
        if full and name == wanted["name"]:
            sharp_probe.arm()

    loader.ready.connect(full_image)
    sharp: list[float] = []

    def show(action, target: str, sharp_out: list[float] | None = None) -> float:  # noqa: ANN001
        """Key (or click) to the first pixels; with ``sharp_out``, also to the full image."""
        wanted["name"] = target
        sharp_probe.disarm()
        t = time.perf_counter()
        probe.disarm()  # armed by image_shown: a paint of the boxes alone does not count
        action()
        first = until_painted(probe)
        if sharp_out is not None:
            done = first if sharp_probe.painted() else until_painted(sharp_probe)
            sharp_out.append((done - t) * 1e3)
        wanted["name"] = None
        return (first - t) * 1e3

    def step() -> None:
        if window.current == names[-1]:
            window.open_image(names[0])
        else:
            window.step(1)

    def next_name() -> str:
        return names[0] if window.current == names[-1] else \
            window.files_panel.neighbour(window.current, 1)

    cold = []
    for _ in range(switches):
        loader.settle()  # nothing in flight ...
        loader.clear()  # ... and nothing cached: the decode is paid in full
        cold.append(show(step, next_name(), sharp))
    warm = []
    for _ in range(switches):
        loader.settle()  # the neighbours are prefetched by now
        warm.append(show(step, next_name()))
    jumps = []
    jump_sharp: list[float] = []
    view = window.files_panel.view
    proxy = window.files_panel.proxy
    for i in jump_targets(len(names), switches, seed):
        loader.settle()
        loader.clear()  # a far image is never cached: an earlier pass may have left it there
        row = proxy.mapFromSource(window.files_panel.model.index(
            window.files_panel.model.row_of(names[i])))
        jumps.append(show(lambda row=row: view.clicked.emit(row), names[i],  # a file-list click
                          jump_sharp))
    loader.ready.disconnect(full_image)
    # The held key starts from the first image, its neighbours prefetched.
    window.open_image(names[0])
    loader.settle()
    QCoreApplication.processEvents()
    ensure_active(window)
    window.view.setFocus()
    key_of.clear()
    key_of.update({name: k for k, name in enumerate(names[1:])})  # key k shows image k + 1
    held = hold_key(lambda k, repeat: queue_key(window.view, repeat), probe,
                    min(hold_keys, len(names) - 1))
    let_go(window.view)
    loader.settle()
    return {"cold_switch_ms": round(statistics.median(cold), 1),
            "cold_switch_sharp_ms": round(statistics.median(sharp), 1),
            "jump_ms": round(statistics.median(jumps), 1),
            "jump_sharp_ms": round(statistics.median(jump_sharp), 1),
            "prefetched_switch_ms": round(statistics.median(warm), 1),
            "prefetched_switch_min_ms": round(min(warm), 1), "held_key": held,
            "held_worst_ms": held["worst_ms"]}


def measure_ours(app: QApplication, images: str, labels: str, hold_keys: int,
                 compare: bool, switches: int = SWITCHES, dense_dir: str = "",
                 dense_boxes: tuple[int, ...] = ()) -> dict[str, object]:
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    window = MainWindow(load_label_set())
    window.resize(1600, 1000)
    window.show()
    app.processEvents()
    probe = PaintProbe(window.view.viewport())
    key_of: dict[str, int] = {}
    previews: list[str] = []
    window.image_shown.connect(lambda name: probe.arm(key_of.get(name)))
    window.loader.preview_loaded.connect(lambda name, _image: previews.append(name))
    reviewed: list[float] = []  # when every file's review is in (not when we next look)
    model = window.files_panel.model

    def note_review() -> None:
        if not reviewed and model.review_complete():
            reviewed.append(time.perf_counter())

    model.progress_changed.connect(note_review)
    t0 = time.perf_counter()
    window.open_dir(images, labels)
    until_painted(probe)
    open_s = time.perf_counter() - t0
    wait(window.files_panel.model.scan_complete)
    status_s = time.perf_counter() - t0
    window.loader.settle()
    out: dict[str, object] = {"open_dir_s": round(open_s, 3), "status_scan_s": round(status_s, 3)}
    out.update(_image_figures(window, probe, key_of, hold_keys, seed=3, switches=switches))
    out["previews_shown"] = len(previews)
    if compare and previews:
        window.loader.previews = False
        out["no_preview"] = _image_figures(window, probe, key_of, hold_keys, seed=4,
                                           switches=switches)
        window.loader.previews = True
    saves = []
    for _ in range(SWITCHES):
        window.editor.toggle_verified()
        t = time.perf_counter()
        window.save()
        saves.append((time.perf_counter() - t) * 1e3)
    window.doc.load(heavy_annotation(), "heavy.jpg", None)
    app.processEvents()
    paints = []
    for _ in range(10):
        t = time.perf_counter()
        window.view.viewport().grab()
        paints.append((time.perf_counter() - t) * 1e3)
    wait(window.files_panel.model.review_complete, timeout=600)
    out["review_scan_s"] = round((reviewed[0] if reviewed else time.perf_counter()) - t0, 2)
    out.update({"save_ms": round(statistics.median(saves), 2),
                "paint_ms": round(statistics.median(paints), 1), "rss_mb": round(rss_mb(), 1)})
    window.doc.mark_saved()
    out["dense"] = [measure_dense(window, probe, os.path.join(dense_dir, f"dense_{n}"), n)
                    for n in dense_boxes]
    window.acts.autosave.setChecked(False)
    window.doc.mark_saved()
    window.close()
    app.processEvents()
    return out


# ---- LabelImg -----------------------------------------------------------------------------
def labelimg_available() -> bool:
    try:
        import labelImg.labelImg  # noqa: F401
    except ImportError:
        return False
    return True


def _labelimg_home() -> tuple[str, str]:
    home = tempfile.mkdtemp()
    os.environ["HOME"] = home  # LabelImg pickles its settings into ~/.labelImgSettings.pkl
    classes = os.path.join(home, "classes.txt")
    with open(classes, "w") as fh:
        fh.write(CLASSES)
    return home, classes


def _arm_on_load(win, probe: PaintProbe, counter: list) -> None:  # noqa: ANN001
    """LabelImg loads synchronously: its new pixmap is set when load_file returns. The probe
    is armed with ``counter[0]``, or what it returns when it is a callable."""
    original = win.load_file

    def load_file(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        result = original(*args, **kwargs)
        probe.arm(counter[0]() if callable(counter[0]) else counter[0])
        return result

    win.load_file = load_file


def measure_labelimg(app: QApplication, images: str, labels: str,
                     hold_keys: int, switches: int = SWITCHES) -> dict[str, object] | None:
    if not labelimg_available():
        return None
    from labelImg.labelImg import MainWindow as LabelImgWindow

    sys.setswitchinterval(DEFAULT_SWITCH_INTERVAL)  # as it runs alone (our loader lowers it)

    home, classes = _labelimg_home()
    win = LabelImgWindow(None, classes, labels)
    win.resize(1600, 1000)
    win.show()
    app.processEvents()
    probe = PaintProbe(win.canvas)
    counter = [0]
    _arm_on_load(win, probe, counter)
    t = time.perf_counter()
    win.import_dir_images(images)
    until_painted(probe)
    open_s = time.perf_counter() - t

    def show(action) -> float:  # noqa: ANN001
        start = time.perf_counter()
        probe.disarm()
        action()
        return (until_painted(probe) - start) * 1e3

    def step() -> None:  # D, wrapping around at the end like ours (small folders)
        if win.cur_img_idx + 1 >= win.img_count:
            win.cur_img_idx = 0
            win.load_file(win.m_img_list[0])
        else:
            win.open_next_image()

    times = [show(step) for _ in range(switches)]
    jumps = []
    for i in jump_targets(win.img_count, switches, 3):
        item = win.file_list_widget.item(i)
        jumps.append(show(lambda item=item: win.file_item_double_clicked(item)))
    win.load_file(win.m_img_list[0])
    win.cur_img_idx = 0
    until_painted(probe)
    ensure_active(win)
    win.canvas.setFocus()

    counter[0] = lambda: win.cur_img_idx - 1  # key k shows image k + 1 (from image 0)
    held = hold_key(lambda k, repeat: queue_key(win.canvas, repeat), probe,
                    min(hold_keys, win.img_count - 1))
    let_go(win.canvas)
    saves = []
    target = os.path.join(home, "out.xml")
    with contextlib.redirect_stdout(io.StringIO()):  # LabelImg prints every save
        for _ in range(SWITCHES):
            t = time.perf_counter()
            win._save_file(target)
            saves.append((time.perf_counter() - t) * 1e3)
    win.dirty = False
    win.close()
    return {"open_dir_s": round(open_s, 3),
            "cold_switch_ms": round(statistics.median(times), 1),
            "jump_ms": round(statistics.median(jumps), 1), "held_key": held,
            "save_ms": round(statistics.median(saves), 2)}


# ---- startup: a fresh process until its first image is painted ----------------------------
def _startup_child(tool: str, images: str, labels: str) -> None:
    """Runs in the child: start the tool as its command does, print the wall time of the first
    painted image, quit. Nothing polls: the probe reports from the event loop after the paint
    (a zero-interval timer would spin a core the tool's decoding threads need)."""
    def report(probe: PaintProbe) -> None:
        if probe.painted():
            print(f"painted {time.time():.6f}", flush=True)
            QCoreApplication.exit(0)

    if tool == "ours":
        QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, tempfile.mkdtemp())
        from labelimg_rel.gui.main_window import MainWindow
        from labelimg_rel.paths import load_label_set

        app = QApplication(sys.argv[:1])
        window = MainWindow(load_label_set())  # what labelimg-rel IMAGE_DIR _ SAVE_DIR runs
        window.resize(1600, 1000)
        probe = PaintProbe(window.view.viewport())
        window.image_shown.connect(lambda _name: probe.arm(0))
        window.open_dir(images, labels)
        window.show()
    else:
        _home, classes = _labelimg_home()
        from labelImg.labelImg import get_main_app

        app, win = get_main_app([sys.argv[0], images, classes, labels])
        win.resize(1600, 1000)
        probe = PaintProbe(win.canvas)
        _arm_on_load(win, probe, [0])
    probe.on_paint = lambda: report(probe)
    QTimer.singleShot(60_000, lambda: QCoreApplication.exit(1))
    sys.exit(app.exec_())


def measure_startup(tool: str, images: str, labels: str, runs: int = 3) -> float:
    """Median seconds from process start to the first painted image."""
    times = []
    for _ in range(runs):
        t0 = time.time()
        out = subprocess.run([sys.executable, os.path.abspath(__file__), "--startup-child", tool,
                              images, labels], capture_output=True, text=True, timeout=120,
                             env={**os.environ, "QT_QPA_PLATFORM": "offscreen"}).stdout
        stamps = [line.split()[1] for line in out.splitlines() if line.startswith("painted ")]
        if stamps:
            times.append(float(stamps[-1]) - t0)
    return round(statistics.median(times), 3) if times else float("nan")


def main() -> None:
    if len(sys.argv) == 5 and sys.argv[1] == "--startup-child":
        _startup_child(*sys.argv[2:])
        return
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--images", type=int, help="default 1,000 photo / 20,000 synthetic frames")
    p.add_argument("--frames", choices=("photo", "synthetic"), default="photo")
    p.add_argument("--hold-seconds", type=float, default=10.0)
    p.add_argument("--startup-runs", type=int, default=3)
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    p.add_argument("--no-labelimg", action="store_true")
    p.add_argument("--no-compare", action="store_true", help="skip the pass without previews")
    p.add_argument("--switches", type=int, default=SWITCHES,
                   help=f"cold switches, prefetched switches and jumps timed (default {SWITCHES})")
    p.add_argument("--dense-boxes", default="10,30",
                   help="box counts of the dense frames (G, Enter, undo, redo, Del), comma "
                        "separated; empty: none (default 10,30: 90 and 870 relations)")
    a = p.parse_args()
    dense = tuple(int(x) for x in a.dense_boxes.split(",") if x.strip())
    n = a.images or (1_000 if a.frames == "photo" else 20_000)
    root = os.path.join(a.dir, f"gui_{n}" if a.frames == "synthetic" else f"gui_photo_{n}")
    images, labels = generate(root, n, a.frames)
    mean_kb = warm_page_cache(images)
    hold_keys = max(1, round(a.hold_seconds * HOLD_HZ))
    settings = tempfile.mkdtemp()
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, settings)
    app = QApplication(sys.argv[:1])
    from labelimg_rel.gui import image_loader

    result: dict[str, object] = {
        "images": n, "frames": a.frames, "mean_file_kb": round(mean_kb),
        "decoder": "simplejpeg" if image_loader.simplejpeg is not None else "qt",
        "loadavg": loadavg()}
    result.update(measure_ours(app, images, labels, hold_keys, not a.no_compare, a.switches,
                               os.path.join(a.dir, "dense"), dense))
    startup_runs = a.startup_runs
    if startup_runs:
        result["startup_s"] = measure_startup("ours", images, labels, startup_runs)
    if a.no_labelimg:
        result["labelimg"] = "skipped (--no-labelimg)"
    elif not labelimg_available():
        result["labelimg"] = "skipped: LabelImg is not installed (pip install labelImg==1.8.6)"
    else:
        theirs = measure_labelimg(app, images, labels, hold_keys, a.switches)
        if startup_runs:
            theirs["startup_s"] = measure_startup("labelimg", images, labels, startup_runs)
        result["labelimg"] = theirs
        result["headline"] = headline(result, theirs)
        result["ratios"] = _ratios(result, theirs)
        if isinstance(result.get("no_preview"), dict):
            result["ratios_no_preview"] = _ratios(result["no_preview"], theirs)
    result["loadavg_end"] = loadavg()
    print(json.dumps(result))


def loadavg() -> list[float]:
    with open("/proc/loadavg") as fh:
        return [float(x) for x in fh.read().split()[:3]]


def headline(ours: dict, theirs: dict) -> dict[str, object]:
    """The like-for-like ratios (ours / LabelImg, below 1: we are faster). LabelImg decodes
    the whole file on every D and has no prefetch, so its D is compared with our D onto a
    frame not decoded yet, until the full-resolution image is on screen (not our preview,
    not our prefetched D); a held key is the same key stream for both."""
    pairs = {"d_to_sharp_frame": ("cold_switch_sharp_ms", "cold_switch_ms"),
             "jump_to_sharp_frame": ("jump_sharp_ms", "jump_ms"),
             "held_d_median": ("held_median", "held_median"),
             "held_d_worst": ("held_worst", "held_worst"),
             "save": ("save_ms", "save_ms")}

    def figure(d: dict, key: str) -> float | None:
        if key.startswith("held_"):
            held = d.get("held_key")
            return held.get(key[5:] + "_ms") if isinstance(held, dict) else None
        value = d.get(key)
        return value if isinstance(value, (int, float)) else None

    out: dict[str, object] = {}
    for name, (mine, theirs_key) in pairs.items():
        a, b = figure(ours, mine), figure(theirs, theirs_key)
        if a is not None and b:
            out[name] = {"ours_ms": a, "labelimg_ms": b, "ratio": round(a / b, 3)}
    return out


def _ratios(ours: dict, theirs: dict) -> dict[str, float]:
    """ours / LabelImg for every figure both have (below 1: we are faster)."""
    def flat(d: dict) -> dict[str, float]:
        out = {k: v for k, v in d.items() if isinstance(v, (int, float))}
        for k in ("median_ms", "worst_ms"):
            if isinstance(d.get("held_key"), dict):
                out[f"held_{k}"] = d["held_key"][k]
        return out

    a, b = flat(ours), flat(theirs)
    return {k: round(a[k] / b[k], 3) for k in b if k in a and b[k]}


if __name__ == "__main__":
    main()

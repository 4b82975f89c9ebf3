"""Seeded fuzz: every CLI command and the window on malformed inputs (tests/fuzz_corpus.py).

Each command runs in its own process with a timeout, so an abort, a segfault or a hang is caught
as such. For every run: the exit code is 0, 1 or 2; stderr holds no traceback and no Python
warning; an exit 2 ends with one ``labelimg-rel:`` line; and no input file changed (only the
command's own output folder, and for ``suggest --write`` files that were well-formed). Many
corpus files go through one process (a folder of bad files), so the whole run stays small.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest
from fuzz_corpus import INT31, Corpus, build, crowded_voc, png_bytes, tree_digest, voc

TIMEOUT_S = 40
# Commands whose failure is owned by another file (see /tmp/fuzz_findings.md); the owner removes
# an entry once fixed. Keyed by run name.
KNOWN_FAILURES: dict[str, str] = {}


@dataclass
class Run:
    name: str
    argv: list[str]
    out: Path | None = None  # the command's own output, excluded from the unchanged check


@dataclass
class Result:
    run: Run
    code: int | None
    stdout: str
    stderr: str
    seconds: float


def _env(tmp: Path) -> dict[str, str]:
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", XDG_DATA_HOME=str(tmp / "xdg"),
               XDG_CONFIG_HOME=str(tmp / "xdg-config"), HOME=str(tmp / "home"),
               PYTHONWARNINGS="default")
    env.pop("PYTHONSTARTUP", None)
    return env


def _execute(run: Run, env: dict[str, str], timeout: float = TIMEOUT_S) -> Result:
    start = time.monotonic()
    try:
        proc = subprocess.run([sys.executable, "-m", "labelimg_rel", *run.argv], env=env,
                              capture_output=True, text=True, errors="replace",
                              timeout=timeout, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired as exc:
        out = exc.stdout.decode(errors="replace") if isinstance(exc.stdout, bytes) else ""
        return Result(run, None, out, "timeout", time.monotonic() - start)
    return Result(run, proc.returncode, proc.stdout, proc.stderr, time.monotonic() - start)


def _runs(c: Corpus, out: Path) -> list[Run]:
    counter = iter(range(10_000))

    def fresh() -> Path:
        return out / f"o{next(counter)}"

    runs: list[Run] = []

    def add(name: str, *argv: object, with_out: bool = False) -> None:
        o = fresh() if with_out else None
        args = [str(a) for a in argv] + (["-o", str(o)] if o is not None else [])
        runs.append(Run(name, args, o))

    add("demo", "demo", fresh(), "-n", "2", "--width", "64", "--height", "64")
    for k, bad in enumerate((["-n", "0"], ["-n", "1e400"], ["--width", "10"])):
        add(f"demo-bad{k}", "demo", fresh(), *bad)
    add("demo-onto-file", "demo", c.pose_files["pose_ok"], "-n", "1")
    add("gui-bad-flag", "--no-such-flag")
    for folder in (c.images, c.bad_images, c.sources):
        tag = folder.name
        add(f"convert-voc-{tag}", "convert", folder, "--to", "voc", "--images", c.sources,
            with_out=True)
        add(f"convert-cml-{tag}", "convert", folder, "--to", "createml-rel", with_out=True)
        if folder == c.sources:
            continue  # annotation files only: nothing for the image-folder commands
        add(f"check-{tag}", "check", folder)
        add(f"check-geometry-{tag}", "check", folder, "--geometry", "--json")
        add(f"suggest-{tag}", "suggest", folder)
        add(f"export-{tag}", "export", "vg", folder, "--include-unlabelled", with_out=True)
        add(f"export-sgg-{tag}", "export", "vg", folder, "--sgg", with_out=True)
    add("export-save-dir", "export", "vg", c.bad_images, "--save-dir", c.images, with_out=True)
    add("check-save-dir", "check", c.bad_images, "--save-dir", c.images)
    for name in ("pose_ok", "pose_badrows", "pose_allbad", "pose_fifo"):
        if name in c.pose_files:
            add(f"export-poses-{name}", "export", "vg", c.bad_images, "--sgg", "--poses",
                c.pose_files[name], with_out=True)
    add("export-bad-fraction", "export", "vg", c.images, "--test-fraction", "nan", with_out=True)
    add("export-onto-file", "export", "vg", c.images, "-o", c.pose_files["pose_ok"])
    for name, folder in c.vg_dirs.items():
        add(f"import-{name}", "import", "vg", folder, with_out=True)
    add("import-missing", "import", "vg", c.root / "no-such-folder", with_out=True)
    add("import-file", "import", "vg", c.pose_files["pose_ok"], with_out=True)
    for name, path in c.pose_files.items():
        add(f"poses-{name}", "poses", "check", c.bad_images, path)
    add("poses-json", "poses", "check", c.bad_images, c.pose_files["pose_badrows"], "--json",
        "--interpolate", "--record-time")
    for name, path in c.stamp_files.items():
        add(f"poses-{name}", "poses", "check", c.bad_images, c.pose_files["pose_ok"],
            "--image-stamps", path)
    for value in ("nan", "inf", "-5", "1e400"):
        add(f"poses-tol{value}", "poses", "check", c.bad_images, c.pose_files["pose_ok"],
            "--tolerance-ms", value)
    for value in ("nan", "-inf", "1e300", "0"):
        add(f"poses-off{value}", "poses", "check", c.bad_images, c.pose_files["pose_ok"],
            "--offset-ms", value, "--interpolate", "--json")
    return runs


def _check_result(res: Result) -> list[str]:
    """Everything wrong with one run, as short lines (empty when it behaved)."""
    name, errs = res.run.name, []
    if res.code is None:
        return [f"{name}: hang (no exit within the timeout)"]
    if res.code not in (0, 1, 2):
        errs.append(f"{name}: exit {res.code} (abort or crash)")
    if "Traceback" in res.stderr or "Traceback" in res.stdout:
        errs.append(f"{name}: traceback: {res.stderr.strip().splitlines()[-1:]}")
    if "Warning:" in res.stderr:
        errs.append(f"{name}: Python warning on stderr: "
                    f"{[ln for ln in res.stderr.splitlines() if 'Warning:' in ln][:1]}")
    if res.code == 2:
        lines = res.stderr.strip().splitlines()
        if not lines or not lines[-1].startswith("labelimg-rel:"):
            errs.append(f"{name}: exit 2 without a final 'labelimg-rel:' line: {lines[-1:]}")
    return errs


# The corpus runs as one case per command family, the big families in a few parts, so no case
# takes more than a few seconds of subprocesses on a loaded machine (all ~100 runs in one test
# took 40-64 s there and hit the per-test limit).
PARTS = {"demo": 1, "gui": 1, "convert": 2, "check": 1, "suggest": 1, "export": 3, "import": 6,
         "poses": 8}
CASES = [f"{family}-{k}" for family, n in PARTS.items() for k in range(n)]


def _family(run: Run) -> str:
    return run.name.split("-", 1)[0]


@dataclass
class Campaign:
    """One corpus and its runs, built once per test process and shared by the cases."""

    corpus: Corpus
    runs: list[Run]
    env: dict[str, str]


@pytest.fixture(scope="module")
def campaign(tmp_path_factory) -> Campaign:
    root = tmp_path_factory.mktemp("fuzz")
    corpus = build(root / "corpus")
    out = root / "out"
    out.mkdir()
    return Campaign(corpus, _runs(corpus, out), _env(root))


def test_the_corpus_covers_every_command(campaign):
    families = {_family(r) for r in campaign.runs}
    assert families == set(PARTS), families ^ set(PARTS)
    assert len(campaign.runs) >= 60 and campaign.corpus.inputs >= 300


@pytest.mark.parametrize("case", CASES)
def test_every_command_survives_the_corpus(campaign, case):
    family, part = case.rsplit("-", 1)
    mine = [r for r in campaign.runs if _family(r) == family][int(part)::PARTS[family]]
    assert mine, case
    before = tree_digest(campaign.corpus.root)
    with ThreadPoolExecutor(max_workers=3) as pool:
        results = list(pool.map(lambda r: _execute(r, campaign.env), mine))
    problems = [p for res in results for p in _check_result(res)
                if res.run.name not in KNOWN_FAILURES]
    after = tree_digest(campaign.corpus.root)
    changed = sorted(k for k in before.keys() | after.keys() if before.get(k) != after.get(k))
    assert not changed, f"inputs changed: {changed[:10]}"
    assert not problems, "\n".join(problems)


# Commands that still block on a FIFO in code this test's author does not own; remove an entry
# once fixed (see /tmp/fuzz_findings.md, finding 1).
FIFO_HANGS: set[str] = set()  # FileStamp.of now refuses FIFOs (finding 1 fixed)
FIFO_RUNS = {"check": ["check"], "check-json": ["check", "--geometry", "--json"],
             "suggest": ["suggest"], "suggest-write": ["suggest", "--write"],
             "export": ["export", "vg", "--include-unlabelled"], "convert": ["convert"]}


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
@pytest.mark.parametrize("name", [
    pytest.param(n, marks=pytest.mark.xfail(strict=False, reason="see fuzz_findings"))
    if n in FIFO_HANGS else n for n in FIFO_RUNS])
def test_fifos_never_hang(tmp_path, name):
    """A FIFO named like an image or annotation is refused or skipped, never opened."""
    corpus = build(tmp_path / "corpus")
    argv = [*FIFO_RUNS[name], str(corpus.fifos)]
    out = tmp_path / "out"
    if name == "export":
        argv.insert(2, str(corpus.fifos))
        argv = argv[:3] + ["--include-unlabelled", "-o", str(out)]
    elif name == "convert":
        argv += ["--to", "voc", "-o", str(out)]
    before = tree_digest(corpus.fifos)
    res = _execute(Run(name, argv), _env(tmp_path), timeout=10)
    assert not _check_result(res), _check_result(res)
    assert tree_digest(corpus.fifos) == before


def test_suggest_write_changes_only_well_formed_files(tmp_path):
    """``suggest --write`` may fill in a readable file; a malformed one stays byte-identical."""
    from labelimg_rel.dataset import load_annotation
    from labelimg_rel.errors import AnnotationFileError

    corpus = build(tmp_path / "corpus")
    before = tree_digest(corpus.root)
    res = _execute(Run("suggest-write", ["suggest", str(corpus.images), "--write"]),
                   _env(tmp_path))
    assert not _check_result(res), _check_result(res)
    after = tree_digest(corpus.root)
    changed = sorted(k for k in before.keys() | after.keys() if before.get(k) != after.get(k))
    pristine = build(tmp_path / "pristine")
    for rel in changed:
        if "/.labelimg-rel/" in f"/{rel}":
            continue  # the write lock and the history of what was written
        assert rel.endswith(".xml"), f"{rel} changed"
        original = pristine.root / rel
        if original.exists():
            try:
                load_annotation(original, [str(pristine.images)])
            except AnnotationFileError as exc:
                pytest.fail(f"{rel} was malformed ({exc.reason}) yet rewritten")
        else:  # a new VOC file beside a readable reference file
            load_annotation(pristine.root / rel.replace(".xml", ".json"), [str(pristine.images)])
    assert changed, "the well-formed files should have been filled in"


def _window_folder(folder: Path) -> Path:
    """The window-aborting cases: absurd sizes and ids at the 32-bit edge, in crowded frames."""
    image = png_bytes((640, 480))
    cases = {
        "wbig": voc(size=(10**30, 48, 3)), "wabs": voc(size=(1_000_000, 1_000_000, 3)),
        "w32": voc(size=(2**31 - 1, 2**31 - 1, 3)), "rid31": voc(rels=[(INT31, 1, "left of", 2)]),
        "bid31": voc([(INT31, "cup", 2, 2, 20, 20), (2, "bowl", 30, 10, 60, 40)],
                     [(1, INT31, "left of", 2)]),
        # 40 boxes: every new relation id must wrap below 2**31 (G + Enter adds 1,559).
        "crowded31": crowded_voc(40, rid=INT31),
    }
    folder.mkdir(parents=True)
    for name, text in cases.items():
        (folder / f"{name}.png").write_bytes(image)
        (folder / f"{name}.xml").write_text(text, encoding="utf-8")
    return folder


WINDOW_SCRIPT = textwrap.dedent("""
    import sys
    from PyQt5.QtWidgets import QApplication
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set
    sys.path[:0] = [sys.argv[2], sys.argv[2] + '/e2e']  # the shared helpers, then this file
    from test_fuzz import exercise_window
    app = QApplication([])
    window = MainWindow(load_label_set())
    window.acts.autosave.setChecked(False)
    window.resize(1000, 700)
    window.show()
    visited = exercise_window(window, sys.argv[1], app.processEvents)
    print("visited", visited)
    window.close()
""")


def exercise_window(window, folder: str, process_events, part: int = 0, parts: int = 1) -> int:
    """Open the folder and, on every image (every ``parts``-th from ``part``): paint, G
    (suggest), Enter (accept all), undo, select everything, then move on (D). Returns the
    number of images shown."""
    window.open_dir(folder)
    window.files_panel.model.finish_scan()
    seen = 0
    for name in list(window.dataset.images)[part::parts]:
        window.open_image(name)
        process_events()
        if window.current != name:
            continue
        seen += 1
        window.view.viewport().grab()
        if window.editor.suggest():
            window.editor.accept_all_pending()
            process_events()
            window.view.viewport().grab()
            window.doc.undo_stack.setIndex(0)  # clean again: nothing to save, nothing asked
        window.scene.select_only(list(window.scene.boxes), list(window.scene.arrows))
        window.relations_panel.refresh()
        process_events()
    return seen


def test_window_survives_ids_and_sizes_at_the_edge(tmp_path):
    """Run in a child process: these cases aborted the whole process (exit 134)."""
    folder = _window_folder(tmp_path / "edge")
    before = tree_digest(folder)
    env = _env(tmp_path)
    proc = subprocess.run([sys.executable, "-c", WINDOW_SCRIPT, str(folder),
                           str(Path(__file__).parents[1])], env=env, capture_output=True, text=True,
                          timeout=120, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr, proc.stderr[-2000:]
    assert "visited" in proc.stdout
    assert tree_digest(folder) == before


@pytest.mark.parametrize(("folder", "part", "parts", "least"),
                         [("images", 0, 2, 50), ("images", 1, 2, 50), ("bad_images", 0, 1, 5)])
def test_window_steps_through_the_malformed_corpus(make_window, qtbot, tmp_path, monkeypatch,
                                                   folder, part, parts, least):
    """The corpus in three cases (in one test it took over a minute under load)."""
    corpus = build(tmp_path / "corpus")
    before = tree_digest(corpus.root)
    escaped: list[str] = []
    monkeypatch.setattr(sys, "excepthook",
                        lambda kind, value, tb: escaped.append(f"{kind.__name__}: {value}"))
    window = make_window(autosave=False)
    from PyQt5.QtWidgets import QApplication

    seen = exercise_window(window, str(getattr(corpus, folder)), QApplication.processEvents,
                           part, parts)
    assert not escaped, escaped[:5]
    assert seen >= least
    assert tree_digest(corpus.root) == before

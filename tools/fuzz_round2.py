"""Issue 22's fuzz and fault campaign as one script: builds the round-two families of
tests/fuzz_corpus.py, runs every command on them (and on the first corpus), injects SIGKILLs at
the N-th rename of the commands that replace folders, and prints the counts the closing note
gives: corpus size, runs, tracebacks, hangs, inputs changed, half-done commands.

    nice .venv/bin/python tools/fuzz_round2.py [--quick] [--workers 2]

A run is *half-done* when it failed (exit 2 or killed) and left something its re-run refuses or
that is not whole: a new file in the inputs, an output folder that exists but is not a complete
result, or a re-run of the same command that exits 2.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

TESTS = Path(__file__).resolve().parent.parent / "tests"
sys.path.insert(0, str(TESTS))

import fuzz_corpus as fc  # noqa: E402 - the tests' own corpus builders
from fuzz_runner import CliResult, cli_env, problems, run_cli  # noqa: E402


@dataclass
class Job:
    name: str
    argv: list[object]
    inputs: list[Path]  # must not change
    out: Path | None = None  # the command's own output (may be written)
    preexec: object = None
    writes_inputs: bool = False  # suggest --write / propagate may fill well-formed files


def _digest(paths: list[Path]) -> dict[str, object]:
    out: dict[str, object] = {}
    for root in paths:
        if not root.exists():
            continue
        if root.is_file():
            out[str(root)] = (root.stat().st_size, root.stat().st_mtime_ns)
            continue
        big = tuple(p for p in root.rglob("*") if p.is_file() and not p.is_symlink()
                    and p.stat().st_size > 64 * 1024 * 1024)
        for rel, value in fc.tree_digest(root, big).items():
            out[str(root / rel)] = value
        for p in big:
            out[str(p)] = (p.stat().st_size, p.stat().st_mtime_ns)
    return out


def _jobs(root: Path, quick: bool) -> tuple[list[Job], int]:
    """Every (command, input) pair of round two; returns them and the number of inputs."""
    jobs: list[Job] = []
    inputs = 0
    outs = iter(range(100_000))

    def out() -> Path:
        return root / "out" / f"o{next(outs)}"

    seq_frames = {"f1.png": fc.png_bytes(), "f2.png": fc.bomb_png(),
                  "f3.jpg": fc.truncated_jpeg(), "f4.png": fc.png_bytes()}
    builders = {"sparse": fc.sparse_huge_folder,
                "crowd300": lambda r: fc.crowded_folder(r, 300),
                "crowd3000": lambda r: fc.crowded_folder(r, 3000),
                "crowd10k": lambda r: fc.crowded_folder(r, 10_000, rels=200),
                "long": fc.long_label_folder,
                "nonutf8": lambda r: Path(os.fsdecode(fc.non_utf8_folder(r))),
                "seq": lambda r: fc.sequence_folder(r, seq_frames)}
    shared = {tag: build(root / "shared") for tag, build in builders.items()}
    seq = shared["seq"]
    cameras = fc.camera_family(root)
    vg_long = fc.vg_import_folder(root / "vglong", long_name=True)
    vg_big = fc.vg_import_folder(root / "vgbig", big_objects=3000)
    inputs += 3 + 1 + 1 + 1 + 2 + 2 + 5 + len(cameras) + 6
    for tag, build in builders.items():
        for cmd in (["check"], ["check", "--geometry", "--json"], ["stats"],
                    ["stats", "--plot", None], ["suggest"], ["suggest", "--write"],
                    ["propagate"], ["propagate", "--refine"], ["export", "vg"],
                    ["export", "vg", "--sgg", "--sgg-jpeg"], ["convert", "--to", "voc"]):
            if quick and tag in ("crowd10k",) and cmd[0] in ("suggest", "propagate"):
                continue
            writes = cmd in (["suggest", "--write"], ["propagate"], ["propagate", "--refine"])
            o = out()
            # a command that may fill its inputs gets its own copy, so the others' stay still
            folder = build(o.with_name(o.name + "-in")) if writes else shared[tag]
            if cmd[0] in ("export", "convert"):
                argv = [*cmd[:2], folder, *cmd[2:]] if cmd[0] == "export" else \
                    ["convert", folder, *cmd[1:]]
                argv += ["-o", o]
            elif None in cmd:
                argv = [cmd[0], folder, "--plot", o.with_suffix(".png")]
            else:
                argv = [cmd[0], folder, *cmd[1:]]
            jobs.append(Job(f"{tag}:{' '.join(str(c) for c in cmd if c)}", argv, [folder], o,
                            writes_inputs=writes))
    frames = fc.sequence_folder(root / "camframes", {})
    poses = root / "poses.csv"
    poses.write_text(fc.POSE_HEADER + f"{fc.T0},{fc.T0},0.5,0.1,0.3\n", encoding="utf-8")
    for name, cam in cameras.items():
        jobs.append(Job(f"camera:{name}", ["check", frames, "--poses", poses, "--camera", cam],
                        [cam, frames]))
    for tag, vg in (("long", vg_long), ("big", vg_big)):
        jobs.append(Job(f"import:{tag}", ["import", "vg", vg, "-o", out()], [vg]))
    o = out()
    jobs.append(Job("import:full-disk", ["import", "vg", vg_big, "-o", o], [vg_big], o,
                    fc.fsize_limit(100_000)))
    o = out()
    jobs.append(Job("demo:full-disk", ["demo", o, "-n", "3", "--width", "640", "--height",
                                       "480"], [], o, fc.fsize_limit(8_000)))
    try:
        bags = fc.truncated_bags(root / "bags")
    except ImportError:
        bags = {}
    inputs += len(bags)
    for name, bag in bags.items():
        for cmd in (["poses", "topics", bag], ["extract", bag, "--topic", "/cam", "-o", out()],
                    ["poses", "check", seq, bag, "--topic", "/pose"],
                    ["export", "vg", seq, "--poses", bag, "--topic", "/pose", "-o", out()]):
            jobs.append(Job(f"bag:{name}:{cmd[0]}", list(cmd), [bag, seq]))
    return jobs, inputs


KILLER = textwrap.dedent("""
    import os, signal, sys
    import labelimg_rel.folder_swap as fs
    hook, nth = sys.argv[1], int(sys.argv[2])
    if sys.argv[3] == "fallback":
        fs._RENAMEAT2 = None
    calls = [0]
    real = getattr(os, hook)
    def call(*a, **k):
        calls[0] += 1
        if calls[0] == nth:
            os.kill(os.getpid(), signal.SIGKILL)
        return real(*a, **k)
    setattr(os, hook, call)
    from labelimg_rel.cli import main
    sys.exit(main(sys.argv[4:]))
""")


def _kill_runs(root: Path, env: dict[str, str]) -> tuple[int, int, int, list[str]]:
    """SIGKILL at the N-th rename/replace of export, import and demo, then re-run: returns
    (runs, kills that landed, half-done, notes)."""
    frames = fc.sequence_folder(root / "killframes", {"f1.png": fc.png_bytes()})
    vg = fc.vg_import_folder(root / "killvg")
    runs = half = landed = 0
    notes: list[str] = []
    cases = []
    for mode in ("exchange", "fallback"):
        for hook in ("rename", "replace"):
            for nth in (1, 2, 3, 4):
                cases.append((f"export-{mode}-{hook}{nth}", mode, hook, nth, "export"))
    for hook in ("rename", "replace"):
        for nth in (1, 2, 3):
            cases.append((f"import-{hook}{nth}", "exchange", hook, nth, "import"))
            cases.append((f"demo-{hook}{nth}", "exchange", hook, nth, "demo"))
    for name, mode, hook, nth, what in cases:
        out = root / "kill" / name / "out"
        out.parent.mkdir(parents=True)
        if what == "export":
            argv = ["export", "vg", frames, "-o", out]
            run_cli("first", argv, env)  # a previous export to replace
        elif what == "import":
            argv = ["import", "vg", vg, "-o", out, "--overwrite"]
        else:
            argv = ["demo", out, "-n", "2", "--width", "64", "--height", "64"]
        proc = subprocess.run([sys.executable, "-c", KILLER, hook, str(nth), mode,
                               *map(str, argv)], env=env, capture_output=True, timeout=120,
                              stdin=subprocess.DEVNULL)
        runs += 1
        killed = proc.returncode == -signal.SIGKILL
        landed += killed
        again = run_cli(f"{name}-rerun", argv, env)
        runs += 1
        if killed and (problems(again) or again.code == 2 or not out.exists()):
            half += 1
            notes.append(f"{name}: killed={killed}, re-run exit {again.code}: "
                         f"{again.stderr.strip()[-200:]}")
    return runs, landed, half, notes


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="skip the slowest combinations")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--keep", action="store_true", help="keep the corpus folder")
    a = p.parse_args()
    root = Path(tempfile.mkdtemp(prefix="fuzz_round2-"))
    env = cli_env(root)
    try:
        jobs, inputs = _jobs(root, a.quick)
        first = fc.build(root / "first")
        inputs += first.inputs
        for tag, folder in (("first-images", first.images), ("first-bad", first.bad_images)):
            for cmd in (["check", folder], ["check", folder, "--geometry"],
                        ["suggest", folder], ["stats", folder]):
                jobs.append(Job(f"{tag}:{cmd[0]}", list(cmd), [first.root]))
        before = {j.name: _digest(j.inputs) for j in jobs}

        def go(job: Job) -> CliResult:
            return run_cli(job.name, job.argv, env, timeout=60,
                           preexec=job.preexec)  # type: ignore[arg-type]

        with ThreadPoolExecutor(max_workers=a.workers) as pool:
            results = list(pool.map(go, jobs))
        tracebacks = hangs = changed = half = 0
        lines: list[str] = []
        for job, res in zip(jobs, results, strict=True):
            bad = problems(res)
            tracebacks += any("traceback" in b for b in bad)
            hangs += res.code is None
            lines += bad
            if not job.writes_inputs or res.code == 2:
                if _digest(job.inputs) != before[job.name]:
                    changed += 1
                    lines.append(f"{job.name}: an input changed")
            if res.code == 2 and job.out is not None and job.out.exists():
                half += 1
                lines.append(f"{job.name}: exit 2 but {job.out} was left")
        kill_runs, landed, kill_half, notes = _kill_runs(root, env)
        print(f"corpus: {inputs} inputs; runs: {len(jobs) + kill_runs} "
              f"({len(jobs)} commands, {kill_runs} with injected SIGKILLs and their re-runs; "
              f"{landed} kills landed mid-write)")
        print(f"tracebacks: {tracebacks}; hangs: {hangs}; inputs changed: {changed}; "
              f"half-done: {half + kill_half}")
        for line in lines + notes:
            print("  " + line)
        slowest = max(results, key=lambda r: r.seconds)
        print(f"slowest run: {slowest.name} {slowest.seconds:.1f} s "
              f"(load average {os.getloadavg()[0]:.2f})")
        return 1 if lines or notes else 0
    finally:
        if not a.keep:
            shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())

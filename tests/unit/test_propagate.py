"""``labelimg-rel propagate`` on a synthetic sequence: static (or drifting) containers, a moving
arm seen by a known camera, frame 0 labelled by hand."""

import hashlib
import os

import numpy as np
import pytest
from PIL import Image, ImageDraw

from labelimg_rel.camera import Camera
from labelimg_rel.camera_io import save_camera
from labelimg_rel.cli import main
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.propagate import propagated_note
from labelimg_rel.spatial import point_predicate_matrix

W, H, N = 640, 360, 8
T0, PERIOD = 1_650_000_000_000_000_000, 200_000_000
CONTAINERS = (("red container", (60, 220, 160, 300), (200, 40, 40)),
              ("orange container", (260, 230, 360, 310), (235, 140, 30)),
              ("yellow container", (470, 215, 570, 295), (230, 210, 40)))
ROBOT = "robot manipulator"


def camera() -> Camera:
    K = np.array([[500.0, 0, W / 2], [0, 500.0, H / 2], [0, 0, 1]])
    R = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])  # base z up, camera looks along base +y
    return Camera.from_krt(K, R, np.array([0.0, 0.3, 1.2]), image_size=(W, H))


def effector(t: float) -> np.ndarray:
    """End effector in base coordinates at frame time t: sweeps left to right, bobbing."""
    return np.array([-0.45 + 0.12 * t, 0.0, 0.35 + 0.05 * np.sin(1.3 * t)])


def robot_box(u: float, v: float) -> tuple[int, int, int, int]:
    return (int(u - 40), int(v - 20), int(u + 40), int(v + 100))  # the arm hangs below it


def _frame(rng, i: int, drift: int, occlude: bool, cam: Camera) -> Image.Image:
    noise = rng.integers(60, 120, size=(H, W, 3), dtype=np.uint8)
    img = Image.fromarray(noise)
    draw = ImageDraw.Draw(img)
    for k, (_label, (x1, y1, x2, y2), colour) in enumerate(CONTAINERS):
        dx = drift * i if k == 0 else 0
        draw.rectangle((x1 + dx, y1, x2 + dx, y2), fill=colour)
        draw.rectangle((x1 + dx + 20, y1 + 20, x1 + dx + 50, y1 + 45), fill=(20, 20, 20))
        draw.ellipse((x2 + dx - 40, y2 - 35, x2 + dx - 15, y2 - 10), fill=(250, 250, 250))
    if occlude:
        draw.rectangle((CONTAINERS[1][1][0] - 10, CONTAINERS[1][1][1] - 10,
                        CONTAINERS[1][1][2] + 10, CONTAINERS[1][1][3] + 10), fill=(90, 90, 90))
    u, v = cam.project(effector(i)[None])[0]
    draw.rectangle(robot_box(u, v), outline=(30, 30, 200), width=6)
    return img


def make_sequence(tmp_path, drift: int = 0, occlude_frame: int | None = None):
    cam = camera()
    rng = np.random.default_rng(3)
    images, labels = tmp_path / "images", tmp_path / "labels"
    images.mkdir()
    labels.mkdir()
    names = []
    for i in range(N):
        name = f"{T0 + i * PERIOD}.jpg"
        _frame(rng, i, drift, i == occlude_frame, cam).save(images / name, quality=92)
        names.append(name)
    first = ImageAnnotation(filename=names[0], width=W, height=H, verified=True)
    for label, rect, _c in CONTAINERS:
        first.add_box(label, rect)
    u, v = cam.project(effector(0)[None])[0]
    first.add_box(ROBOT, robot_box(u, v))
    write_voc(first, labels / (names[0][:-4] + ".xml"))
    rows = ["timestamp,x,y,z"]
    for k in range(-10, N * 20 + 10):  # 100 Hz poses, exact at every frame time
        t = T0 + k * 10_000_000
        x, y, z = effector(k / 20)
        rows.append(f"{t},{x:.9f},{y:.9f},{z:.9f}")
    (tmp_path / "poses.csv").write_text("\n".join(rows) + "\n")
    save_camera(cam, tmp_path / "camera.json")
    return images, labels, names, cam


def tree(folder) -> dict[str, str]:
    return {n: hashlib.sha256((folder / n).read_bytes()).hexdigest()
            for n in sorted(os.listdir(folder)) if not n.startswith(".")}  # not the history


def test_camera_moves_the_robot_and_relations_follow_the_effector(tmp_path, capsys):
    images, labels, names, cam = make_sequence(tmp_path)
    # frame 5 already has a (human) file: never touched, and it becomes the source after it
    keep = ImageAnnotation(filename=names[5], width=W, height=H)
    keep.add_box("red container", (60, 220, 160, 300))
    write_voc(keep, labels / (names[5][:-4] + ".xml"))
    before = (labels / (names[5][:-4] + ".xml")).read_bytes()
    assert main(["propagate", str(images), "--save-dir", str(labels), "--poses",
                 str(tmp_path / "poses.csv"), "--camera", str(tmp_path / "camera.json")]) == 0
    out = capsys.readouterr().out
    assert "filled 6 frame(s)" in out and "2 frame(s) with a file left untouched" in out
    assert (labels / (names[5][:-4] + ".xml")).read_bytes() == before
    for i in (1, 2, 3, 4):
        ann = read_voc(labels / (names[i][:-4] + ".xml"))
        assert propagated_note(ann) == names[0] and not ann.verified
        boxes = {b.label: b for b in ann.boxes.values()}
        for label, rect, _c in CONTAINERS:
            assert boxes[label].rect == rect
        u, v = cam.project(effector(i)[None])[0]
        assert boxes[ROBOT].rect == pytest.approx(robot_box(u, v), abs=2)
        points = np.array([b.center for b in ann.boxes.values()])
        points[-1] = (u, v)
        mat = point_predicate_matrix(points)
        ids = list(ann.boxes)
        truth = {(ids[a], mat[a, b], ids[b]) for a in range(4) for b in range(4) if a != b}
        assert {r.key for r in ann.relations.values()} == truth
    assert len(read_voc(labels / (names[6][:-4] + ".xml")).boxes) == 1  # from frame 5


def test_without_a_camera_containers_are_right_and_the_robot_stays(tmp_path, capsys):
    images, labels, names, _cam = make_sequence(tmp_path)
    first = read_voc(labels / (names[0][:-4] + ".xml"))
    assert main(["propagate", str(images), "--save-dir", str(labels), "--until", names[3]]) == 0
    assert "filled 3 frame(s)" in capsys.readouterr().out
    for i in (1, 2, 3):
        ann = read_voc(labels / (names[i][:-4] + ".xml"))
        assert [b.rect for b in ann.boxes.values()] == [b.rect for b in first.boxes.values()]
        assert len(ann.relations) == 12
    assert not (labels / (names[4][:-4] + ".xml")).exists()
    again = tree(labels)
    assert main(["propagate", str(images), "--save-dir", str(labels), "--until", names[3]]) == 0
    assert "filled 0 frame(s)" in capsys.readouterr().out
    assert tree(labels) == again  # a second run touches nothing


def test_refine_follows_a_drifting_container_and_flags_a_lost_one(tmp_path, capsys):
    images, labels, names, _cam = make_sequence(tmp_path, drift=4, occlude_frame=3)
    assert main(["propagate", str(images), "--save-dir", str(labels), "--refine"]) == 1
    out = capsys.readouterr().out
    assert f"flagged: {names[3]}: box(es) 2" in out and "1 box(es) flagged" in out
    for i in range(1, N):
        ann = read_voc(labels / (names[i][:-4] + ".xml"))
        red = next(b for b in ann.boxes.values() if b.label == "red container")
        assert red.xmin == pytest.approx(60 + 4 * i, abs=3)
    lost = read_voc(labels / (names[3][:-4] + ".xml"))
    assert any('flagged_boxes="2"' in x for x in lost.extra_xml)


def test_bad_arguments_are_one_line_errors(tmp_path, capsys):
    images, labels, names, _cam = make_sequence(tmp_path)
    before = tree(labels)
    assert main(["propagate", str(images), "--save-dir", str(labels), "--poses",
                 str(tmp_path / "poses.csv")]) == 2
    assert "go together" in capsys.readouterr().err
    assert main(["propagate", str(images), "--save-dir", str(labels), "--until", "x.jpg"]) == 2
    assert "no such image" in capsys.readouterr().err
    assert tree(labels) == before


def test_propagated_relations_are_spelled_as_in_the_predicate_set(tmp_path, capsys):
    images, labels, names, _cam = make_sequence(tmp_path)
    preds = tmp_path / "preds.txt"
    preds.write_text("Left_of\nRight_of\nAbove\nBelow\n")
    assert main(["propagate", str(images), "--save-dir", str(labels), "--until", names[1],
                 "--predicates", str(preds)]) == 0
    ann = read_voc(labels / (names[1][:-4] + ".xml"))
    assert len(ann.relations) == 12
    assert {r.predicate for r in ann.relations.values()} <= {"Left_of", "Right_of", "Above",
                                                             "Below"}
    assert main(["check", str(images), "--save-dir", str(labels), "--predicates",
                 str(preds)]) == 0  # the set's own names: nothing unknown
    assert "unknown_predicate" not in capsys.readouterr().out

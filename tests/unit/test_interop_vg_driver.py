"""The export read by the Visual Genome python driver itself (``visual_genome.local``), the way
its README says: split scene_graphs.json by image id, then get_scene_graphs. Every image,
object and relation arrives with our names, boxes and ids."""

import json

import pytest

from labelimg_rel.cli import main

local = pytest.importorskip("visual_genome.local", reason="the VG driver is in [interop]")


def test_the_vg_driver_reads_every_scene_graph(demo_data, tmp_path):
    out = tmp_path / "vg"
    assert main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"],
                 "-o", str(out)]) == 0
    data_dir, by_id = f"{out}/", f"{tmp_path}/by-id/"  # the driver joins by + on strings
    local.save_scene_graphs_by_id(data_dir=data_dir, image_data_dir=by_id)
    graphs = local.get_scene_graphs(data_dir=data_dir, image_data_dir=by_id)
    objects = {e["image_id"]: e["objects"] for e in
               json.loads((out / "objects.json").read_text())}
    relations = {e["image_id"]: e["relationships"] for e in
                 json.loads((out / "relationships.json").read_text())}
    assert sorted(g.image.id for g in graphs) == sorted(objects)
    for graph in graphs:
        ours = {o["object_id"]: o for o in objects[graph.image.id]}
        assert {o.id for o in graph.objects} == set(ours)
        for obj in graph.objects:
            mine = ours[obj.id]
            assert (obj.x, obj.y, obj.width, obj.height) == (mine["x"], mine["y"], mine["w"],
                                                             mine["h"])
            assert obj.names == mine["names"]
        theirs = sorted((r.id, r.subject.id, r.predicate, r.object.id)
                        for r in graph.relationships)
        assert theirs == sorted((r["relationship_id"], r["subject"]["object_id"], r["predicate"],
                                 r["object"]["object_id"]) for r in relations[graph.image.id])
    assert sum(len(g.relationships) for g in graphs) > 0

"""An MJCF scene as terrain from Python, as `--terrain scene.xml` is on the command line: the
bundled example's scene (`motionopt example`, `quickstart.sh scene`) read by Terrain.file,
and the example walk optimized on it to the command line's motion bit for bit, with the
scene given as a Terrain, a path or the config's terrain keys."""
import json
import os
import subprocess

import numpy as np
import pytest

import motionopt
from conftest import CLI

ITERS = 20
# example_scene.yaml's keys as keyword arguments (the terrain aside).
KEYS = dict(step_size=0.002, auto_compute_body_constraints=True,
            char_point_samples={"mesh_num_points": 48}, exp_name="example_scene", seed=1)


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    folder = tmp_path_factory.mktemp("example")
    subprocess.run([CLI, "example", "--out-dir", str(folder)], check=True, capture_output=True)
    return folder


@pytest.fixture(scope="module")
def character(example):
    return motionopt.Character(str(example / "humanoid_example.xml"))


def test_scene_file_is_a_scene_terrain_signed_by_primitives(example):
    scene = motionopt.Terrain.file(str(example / "scene_terrain.xml"))
    assert scene.kind == "scene" and scene.backend == "primitives"
    assert scene.source.endswith("scene_terrain.xml")
    # Above the floor plane before the stairs; inside the first step (0.12 m high, from x 1.5),
    # 0.06 m under its top and 0.1 m behind its front face.
    phi, grad = scene.signed_distance([[-0.5, 0.0, 0.3], [1.6, 0.0, 0.06]], gradient=True)
    np.testing.assert_allclose(phi, [0.3, -0.06], atol=1e-12)
    np.testing.assert_allclose(grad, [[0, 0, 1], [0, 0, 1]], atol=1e-12)
    # Another backend over the same scene agrees within its voxel.
    vdb = motionopt.Terrain.file(str(example / "scene_terrain.xml"), backend="vdb",
                                 voxel_size=0.03, exterior_band=0.5, interior_band=0.3)
    np.testing.assert_allclose(vdb.signed_distance([[-0.5, 0.0, 0.3], [1.6, 0.0, 0.06]]),
                               phi, atol=0.03)
    # A scene is not a mesh file.
    with pytest.raises(ValueError, match="not a mesh file"):
        motionopt.Terrain.mesh(str(example / "scene_terrain.xml"))


def test_optimize_on_the_scene_equals_cli_bit_for_bit(example, character, tmp_path):
    motion = str(example / "walk_stairs.pkl")
    cli_out, cli_summary = tmp_path / "cli.pkl", tmp_path / "cli.json"
    subprocess.run([CLI, "optimize", "--config", str(example / "example_scene.yaml"), "--motion",
                    motion, "--set", "num_iters=%d" % ITERS, "--out", str(cli_out),
                    "--summary", str(cli_summary), "-q"], check=True, capture_output=True)
    summary = json.loads(cli_summary.read_text())
    assert summary["backend"] == "primitives"

    clip = motionopt.read_motion(motion, character)
    xml = str(example / "scene_terrain.xml")
    as_terrain = motionopt.optimize(character, clip, motionopt.Terrain.file(xml),
                                    num_iters=ITERS, **KEYS)
    as_path = motionopt.optimize(character, clip, xml, num_iters=ITERS, **KEYS)
    as_keys = motionopt.optimize(character, clip, terrain={"file": xml, "backend": "primitives"},
                                 num_iters=ITERS, **KEYS)
    for result in (as_terrain, as_path, as_keys):
        assert result.backend == "primitives"
        assert result.before == summary["before"] and result.after == summary["after"]
        assert result.body_constraints_source == summary["body_constraints"]["source"]
        out = tmp_path / "py.pkl"
        motionopt.write_motion(str(out), result.motion_file, character)
        assert out.read_bytes() == cli_out.read_bytes()
    assert as_terrain.after["PENETRATION_LOSS"] <= as_terrain.before["PENETRATION_LOSS"]


def test_include_visual_geoms_reaches_the_scene(example, character, tmp_path):
    # The floor, and a visual-only slab (contype = conaffinity = 0) through the walk.
    scene = tmp_path / "visual.xml"
    scene.write_text(
        '<mujoco><worldbody><geom name="floor" type="plane" size="0 0 1"/>'
        '<geom name="slab" type="box" pos="2 0 0.5" size="3 2 0.5" contype="0" conaffinity="0"/>'
        "</worldbody></mujoco>")
    plain = motionopt.Terrain.file(str(scene))
    with_visual = motionopt.Terrain.file(str(scene), include_visual_geoms=True)
    np.testing.assert_allclose(plain.signed_distance([[2.0, 0.0, 0.5]]), [0.5], atol=1e-12)
    np.testing.assert_allclose(with_visual.signed_distance([[2.0, 0.0, 0.5]]), [-0.5], atol=1e-12)

    clip = motionopt.read_motion(str(example / "walk_stairs.pkl"), character)
    by_terrain = motionopt.evaluate(character, clip, with_visual, **KEYS)
    by_path = motionopt.evaluate(character, clip,
                                 terrain={"file": str(scene), "include_visual_geoms": True}, **KEYS)
    assert by_path == by_terrain
    without = motionopt.evaluate(character, clip, str(scene), **KEYS)
    assert without["PENETRATION_LOSS"] < by_path["PENETRATION_LOSS"]

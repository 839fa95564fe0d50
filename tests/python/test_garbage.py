"""Every public function given garbage (wrong shapes, wrong dtypes, NaN, missing or broken
files, wrong types) raises a Python exception whose message says what was wrong, and the
interpreter survives (the tests run in-process: a crash fails the whole file)."""
import os

import numpy as np
import pytest

import motionopt
import motionopt.parc as mparc
from conftest import HUMANOID, case_dir

SFU = os.path.join(case_dir("sfu"), "input.pkl")
NAN = float("nan")


@pytest.fixture(scope="module")
def clip(humanoid):
    return motionopt.read_motion(SFU, humanoid)


def raises(exc, match, fn, *args, **kwargs):
    with pytest.raises(exc, match=match) as info:
        fn(*args, **kwargs)
    assert str(info.value).strip(), "empty message"
    return info.value


def with_nan(a, index):
    a = np.array(a, dtype=np.float64, copy=True)
    a[index] = NAN
    return a


def test_character(tmp_path):
    raises(FileNotFoundError, "no such file", motionopt.Character, str(tmp_path / "none.xml"))
    raises(ValueError, "directory", motionopt.Character, str(tmp_path))
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body name='a'><joint type='slide'/></body></worldbody></mujoco>")
    raises((ValueError, RuntimeError), "bad.xml", motionopt.Character, str(bad))
    bad.write_bytes(b"\x00\xff not xml")
    raises((ValueError, RuntimeError), "bad.xml", motionopt.Character, str(bad))
    raises(TypeError, "", motionopt.Character, 42)
    raises((ValueError, RuntimeError), "", motionopt.Character.from_mjcf_string, "<mujoco/>")


def test_motion(clip):
    m = clip.motion
    T = m.num_frames
    raises(ValueError, r"root_pos: expected shape \(N, 3\), got \(%d, 4\)" % T, motionopt.Motion, m.root_rot, m.root_rot, m.joint_rot)
    raises(ValueError, "root_rot: expected shape", motionopt.Motion, m.root_pos, m.root_rot[:-1], m.joint_rot)
    raises(ValueError, "joint_rot: expected shape", motionopt.Motion, m.root_pos, m.root_rot, m.joint_rot[..., :3])
    raises(ValueError, "contacts: expected shape", motionopt.Motion, m.root_pos, m.root_rot, m.joint_rot, m.contacts[0])
    raises(TypeError, "float32 or float64.*int64", motionopt.Motion, m.root_pos.astype(np.int64), m.root_rot, m.joint_rot)
    raises(TypeError, "float32 or float64.*complex", motionopt.Motion, m.root_pos.astype(complex), m.root_rot, m.joint_rot)
    raises(ValueError, r"root_pos: non-finite value nan at index \(2, 1\)", motionopt.Motion, with_nan(m.root_pos, (2, 1)), m.root_rot, m.joint_rot)
    raises(ValueError, "joint_rot: non-finite", motionopt.Motion, m.root_pos, m.root_rot, with_nan(m.joint_rot, (0, 3, 2)))
    raises(ValueError, "at least one frame", motionopt.Motion, np.zeros((0, 3)), np.zeros((0, 4)), np.zeros((0, 14, 4)))
    raises(ValueError, "fps", motionopt.Motion, m.root_pos, m.root_rot, m.joint_rot, fps=-1.0)
    raises(ValueError, "loop_mode", motionopt.Motion, m.root_pos, m.root_rot, m.joint_rot, loop_mode="SOMETIMES")
    raises(TypeError, "root_pos: expected an array", motionopt.Motion, None, m.root_rot, m.joint_rot)
    raises(TypeError, "array of numbers", motionopt.Motion, "abc", m.root_rot, m.joint_rot)


def test_motion_against_character(humanoid, clip):
    m = clip.motion
    short = motionopt.Motion(m.root_pos, m.root_rot, m.joint_rot[:, :5], m.contacts)
    for fn in (motionopt.fk, motionopt.params):
        raises(ValueError, "joint", fn, humanoid, short)
    zero = motionopt.Motion(m.root_pos, np.zeros_like(m.root_rot), m.joint_rot, m.contacts)
    raises(ValueError, "root_rot|quaternion", motionopt.fk, humanoid, zero)
    wide = motionopt.Motion(m.root_pos, m.root_rot, m.joint_rot, np.ones((m.num_frames, 7)))
    raises(ValueError, "contact", motionopt.evaluate, humanoid, wide, clip.terrain)
    raises(TypeError, "motion: expected a motionopt.Motion", motionopt.fk, humanoid, "walk.pkl")


def test_params(humanoid, clip):
    p = motionopt.params(humanoid, clip)
    raises(ValueError, "joint_dof: expected shape", motionopt.fk, humanoid, (p[0], p[1], p[2][:, :-1]))
    raises(ValueError, "root_exp_map: expected shape", motionopt.fk, humanoid, (p[0], p[1][:-1], p[2]))
    raises(ValueError, "non-finite", motionopt.fk, humanoid, (with_nan(p[0], (0, 0)), p[1], p[2]))
    raises(ValueError, "non-finite", motionopt.evaluate, humanoid, (p[0], p[1], with_nan(p[2], (3, 3))), source=clip)
    raises(ValueError, "source: needed", motionopt.evaluate, humanoid, p)
    raises(ValueError, "frames", motionopt.evaluate, humanoid, (p[0][:-1], p[1][:-1], p[2][:-1]), source=clip)
    raises(ValueError, "frames", motionopt.motion_from_params, humanoid, (p[0][:-1], p[1][:-1], p[2][:-1]), clip)


def test_files(humanoid, clip, tmp_path):
    raises(FileNotFoundError, "no such file", motionopt.read_motion, str(tmp_path / "none.pkl"), humanoid)
    junk = tmp_path / "junk.pkl"
    junk.write_bytes(b"\x80\x04garbage that is no pickle")
    raises((ValueError, RuntimeError), "junk.pkl", motionopt.read_motion, str(junk), humanoid)
    js = tmp_path / "junk.json"
    js.write_text('{"motion_data": {"root_pos": [[1, 2]]}}')
    raises((ValueError, RuntimeError), "junk.json", motionopt.read_motion, str(js), humanoid)
    raises(ValueError, "format", motionopt.read_motion, SFU, humanoid, format="xml")
    raises((ValueError, RuntimeError, OSError), "", motionopt.write_motion, str(tmp_path / "no" / "dir" / "x.pkl"), clip, humanoid)
    raises((ValueError, RuntimeError), "extension|format", motionopt.write_motion, str(tmp_path / "x.txt"), clip, humanoid)
    raises(TypeError, "", motionopt.write_motion, str(tmp_path / "x.pkl"), 42, humanoid)
    raises(TypeError, "body_constraints", motionopt.write_motion, str(tmp_path / "x.pkl"), clip, humanoid, body_constraints=5)


def test_terrain(tmp_path):
    hf = np.zeros((4, 5))
    raises(ValueError, r"hf: expected shape \(N, N\)", motionopt.Terrain.heightfield, hf[0], (0, 0), 0.1)
    raises(TypeError, "hf: expected a float32 or float64 array, got dtype int", motionopt.Terrain.heightfield, hf.astype(int), (0, 0), 0.1)
    raises(ValueError, "hf: non-finite", motionopt.Terrain.heightfield, with_nan(hf, (1, 2)), (0, 0), 0.1)
    raises(ValueError, "min_point: expected shape", motionopt.Terrain.heightfield, hf, (0, 0, 0), 0.1)
    raises(ValueError, "min_point: non-finite", motionopt.Terrain.heightfield, hf, (NAN, 0), 0.1)
    raises(ValueError, "dx", motionopt.Terrain.heightfield, hf, (0, 0), -0.1)
    raises(ValueError, "dx", motionopt.Terrain.heightfield, hf, (0, 0), NAN)
    raises(ValueError, "terrain.backend", motionopt.Terrain.heightfield, hf, (0, 0), 0.1, backend="magic")
    raises(ValueError, "terrain.voxel_sizee|nearest|unknown", motionopt.Terrain.heightfield, hf, (0, 0), 0.1, voxel_sizee=0.1)
    raises(ValueError, "voxel_size", motionopt.Terrain.heightfield, hf, (0, 0), 0.1, backend="vdb", voxel_size=-1.0)
    raises(FileNotFoundError, "no such file", motionopt.Terrain.mesh, str(tmp_path / "none.obj"))
    raises(FileNotFoundError, "no such file", motionopt.Terrain.file, str(tmp_path / "none.ply"))
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=float)
    raises(ValueError, "faces\\[0\\]: vertex index 7", motionopt.Terrain.mesh, v, np.array([[0, 1, 7]]))
    raises(TypeError, "faces: expected an \\(M, 3\\) integer array", motionopt.Terrain.mesh, v, v)
    raises(TypeError, "faces", motionopt.Terrain.mesh, v)
    raises(ValueError, "vertices: non-finite", motionopt.Terrain.mesh, with_nan(v, (1, 1)), np.array([[0, 1, 2]]))
    # An open mesh: vdb's flood-filled grid needs it closed; embree signs it by winding number.
    raises(ValueError, "closed", motionopt.Terrain.mesh, v, np.array([[0, 1, 2]]), backend="vdb")
    motionopt.Terrain.mesh(v, np.array([[0, 1, 2]]), backend="embree")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
    raises((ValueError, RuntimeError), "bad.obj", motionopt.Terrain.mesh, str(bad))
    raises((ValueError, RuntimeError), "unknown extension", motionopt.Terrain.file, __file__)
    t = motionopt.Terrain.heightfield(hf, (0, 0), 0.1)
    raises(ValueError, r"points: expected shape \(N, 3\)", t.signed_distance, np.zeros((3, 2)))
    raises(ValueError, "points: non-finite", t.signed_distance, with_nan(np.zeros((3, 3)), (2, 2)))


def test_evaluate_optimize_constraints(humanoid, clip, tmp_path):
    t = clip.terrain
    raises(ValueError, "w_contactt.*w_contact", motionopt.evaluate, humanoid, clip, w_contactt=1.0)
    raises(ValueError, "w_contact", motionopt.evaluate, humanoid, clip, w_contact=-1.0)
    raises(ValueError, "w_contact", motionopt.evaluate, humanoid, clip, w_contact="lots")
    raises(TypeError, "config value", motionopt.evaluate, humanoid, clip, w_contact=object())
    raises(ValueError, "body_points: .* lists", motionopt.evaluate, humanoid, clip, body_points=[np.zeros((1, 3))])
    raises(ValueError, r"body_points\[0\]: expected shape", motionopt.evaluate, humanoid, clip, body_points=[np.zeros((1, 2))] * humanoid.num_bodies)
    raises(ValueError, r"body_points\[1\]: non-finite", motionopt.evaluate, humanoid, clip, body_points=[np.zeros((1, 3)), np.full((1, 3), NAN)] + [np.zeros((1, 3))] * (humanoid.num_bodies - 2))
    raises(TypeError, "body_points", motionopt.evaluate, humanoid, clip, body_points=np.zeros((3, 3)))
    raises(TypeError, "body_constraints", motionopt.evaluate, humanoid, clip, body_constraints=[[1, 2, 3]])
    far = [[motionopt.BodyConstraint(0, 999, (0, 0, 0))]] + [[] for _ in range(humanoid.num_bodies - 1)]
    raises(ValueError, "body_constraints.*frame", motionopt.evaluate, humanoid, clip, body_constraints=far)
    raises(ValueError, "point: non-finite", motionopt.BodyConstraint, 0, 1, (NAN, 0, 0))
    raises(ValueError, r"point: expected shape \(3,\)", motionopt.BodyConstraint, 0, 1, (0, 0))
    raises(FileNotFoundError, "no such file", motionopt.evaluate, humanoid, clip, str(tmp_path / "none.obj"))
    raises(TypeError, "terrain: expected", motionopt.evaluate, humanoid, clip, 3.5)
    raises(ValueError, "terrain.backend", motionopt.evaluate, humanoid, clip, terrain={"backend": "voxels"})
    raises(ValueError, "terrain.voxel_sizee|nearest|unknown", motionopt.optimize, humanoid, clip, terrain={"voxel_sizee": 1})
    raises(FileNotFoundError, "no such file", motionopt.constraints, humanoid, clip, terrain={"file": str(tmp_path / "none.xml")})
    bare = motionopt.Motion(clip.motion.root_pos, clip.motion.root_rot, clip.motion.joint_rot, clip.motion.contacts)
    raises(ValueError, "terrain", motionopt.evaluate, humanoid, bare)
    raises(ValueError, "num_iters", motionopt.optimize, humanoid, clip, num_iters=-3)
    raises(ValueError, "step_size", motionopt.optimize, humanoid, clip, step_size=NAN)
    raises(ValueError, "num_iters", motionopt.optimize, humanoid, clip, num_iters="many")
    raises(TypeError, "callback", motionopt.optimize, humanoid, clip, callback=3)
    raises(ValueError, "projection", motionopt.constraints, humanoid, clip, projection="nearest")
    raises(ValueError, "body_constraint_projection", motionopt.constraints, humanoid, clip, body_constraint_projection="x")
    raises(ValueError, "char_point_samples.box_dim_x", motionopt.body_points, humanoid, char_point_samples={"box_dim_x": -2})
    raises(ValueError, "char_point_samples.box_dimx|nearest", motionopt.body_points, humanoid, char_point_samples={"box_dimx": 2})
    raises(FileNotFoundError, "body_points_file: no such file", motionopt.body_points, humanoid, body_points_file=str(tmp_path / "p.json"))
    raises(ValueError, "contacts: non-finite", motionopt.Motion, clip.motion.root_pos, clip.motion.root_rot,
           clip.motion.joint_rot, with_nan(clip.motion.contacts, (0, 0)))


def test_parc_module_rejects_garbage(humanoid, clip):
    m = clip.motion
    p = motionopt.params(humanoid, clip)
    hf_terrain = type("SubTerrain", (), {})()
    hf_terrain.hf, hf_terrain.min_point, hf_terrain.dxdy = clip.terrain.heightfield_arrays[0], np.array(clip.terrain.heightfield_arrays[1]), np.array([0.4, 0.4])
    points = motionopt.body_points(humanoid)
    w = dict(w_root_pos=1.0, w_root_rot=10.0, w_joint_rot=1.0, w_smoothness=10.0, w_penetration=100.0,
             w_contact=100.0, w_sliding=1000.0, w_body_constraints=500.0, w_jerk=1.0, max_jerk=1000.0)
    args = dict(tgt_root_pos=p[0], tgt_root_rot=p[1], tgt_joint_dof=p[2], src_root_pos=m.root_pos,
                src_root_rot_quat=m.root_rot, src_joint_rot=m.joint_rot, src_body_vels=None,
                src_body_rot_vels=None, contacts=m.contacts, terrain=hf_terrain, body_points=points,
                char_model=humanoid, body_constraints=None, **w)
    total, losses = mparc.motion_terrain_contact_loss(**args)  # plain numpy works
    assert isinstance(total, float) and losses[mparc.LossType.PENETRATION_LOSS] > 0
    raises(TypeError, "char_model: expected a PARC KinCharModel", mparc.motion_terrain_contact_loss, **dict(args, char_model=object()))
    raises(TypeError, "terrain: expected a PARC SubTerrain", mparc.motion_terrain_contact_loss, **dict(args, terrain="flat"))
    skew = type("SubTerrain", (), {"hf": hf_terrain.hf, "min_point": hf_terrain.min_point, "dxdy": np.array([0.4, 0.5])})()
    raises(ValueError, "dxdy: square cells", mparc.motion_terrain_contact_loss, **dict(args, terrain=skew))
    raises(ValueError, "non-finite", mparc.motion_terrain_contact_loss, **dict(args, tgt_root_pos=with_nan(p[0], (1, 1))))
    raises(ValueError, "joint_dof: expected shape", mparc.motion_terrain_contact_loss, **dict(args, tgt_joint_dof=p[2][:, :4]))
    raises(TypeError, "body_points", mparc.motion_terrain_contact_loss, **dict(args, body_points=None))
    raises(TypeError, "src_root_pos: expected", mparc.motion_terrain_contact_loss, **dict(args, src_root_pos=None))
    raises(AttributeError, "", mparc.motion_terrain_contact_loss, **dict(args, body_constraints=[[object()]]))
    raises(ValueError, "w_contact", mparc.motion_terrain_contact_loss, **dict(args, w_contact=-5.0))
    frames = mparc.MotionFrames(root_pos=m.root_pos, root_rot=m.root_rot, joint_rot=m.joint_rot, contacts=m.contacts)
    opt_args = dict(src_motion_frames=frames, body_points=points, terrain=hf_terrain, char_model=humanoid,
                    num_iters=2, step_size=1e-3, body_constraints=None, exp_name="", use_wandb=False,
                    log_file=None, **w)
    out = mparc.motion_contact_optimization(**opt_args)
    assert isinstance(out, mparc.MotionFrames) and out.root_pos.shape == m.root_pos.shape
    raises(TypeError, "src_motion_frames", mparc.motion_contact_optimization, **dict(opt_args, src_motion_frames=object()))
    raises(ValueError, "num_iters", mparc.motion_contact_optimization, **dict(opt_args, num_iters=-1))
    raises(ValueError, "step_size", mparc.motion_contact_optimization, **dict(opt_args, step_size=-1.0))
    raises(ValueError, "", mparc.simplified_motion_optimization, frames, humanoid, -1, 1e-3, 1.0, 1.0, 1.0, 1.0)
    raises(ValueError, "root_rot: expected shape", mparc.compute_approx_body_constraints, m.root_pos, m.root_pos, m.joint_rot, m.contacts, humanoid, hf_terrain)
    raises(ValueError, "projection", mparc.compute_approx_body_constraints, m.root_pos, m.root_rot, m.joint_rot, m.contacts, humanoid, hf_terrain, projection="x")
    raises(ValueError, "non-finite", mparc.simplified_motion_loss, with_nan(p[0], (0, 0)), p[1], p[2], m.root_pos, m.root_rot, m.joint_rot, humanoid, 1.0, 1.0, 1.0, 1.0)

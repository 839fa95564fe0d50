"""The numpy API gives the command line's numbers bit for bit on PARC's two shared cases:
every term and the gradient (`motionopt eval`), and the optimized motion (`motionopt
optimize`, compared as the files both write and as arrays)."""
import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import motionopt
from conftest import CASES, CLI, HUMANOID, case_dir, load_weights

ITERS = 40  # enough for every term to move; each run takes a fraction of a second


def run_cli(*args):
    out = subprocess.run([CLI, *args], check=True, capture_output=True, text=True)
    return out.stdout


@pytest.fixture(scope="module", params=CASES)
def case(request):
    name = request.param
    weights = load_weights(name)
    weights.pop("num_iters")
    return name, os.path.join(case_dir(name), "input.pkl"), os.path.join(case_dir(name), "weights.yaml"), weights


def test_eval_terms_and_gradient_equal_cli_bit_for_bit(case, humanoid, tmp_path):
    name, motion, config, weights = case
    grad_file = tmp_path / "grad.json"
    cli = json.loads(run_cli("eval", "--char", HUMANOID, "--motion", motion, "--config", config,
                             "--grad", str(grad_file)))
    clip = motionopt.read_motion(motion, humanoid)
    ours, grad = motionopt.evaluate(humanoid, clip, gradient=True, **weights)
    cli.pop("metrics")  # eval's skating metrics (issue 13) are not terms
    assert set(ours) == set(cli)
    for term, value in cli.items():
        assert ours[term] == value, (name, term, ours[term], value)
    cli_grad = json.loads(grad_file.read_text())
    for key in ("root_pos", "root_rot_expmap", "joint_dof"):
        np.testing.assert_array_equal(grad[key], np.array(cli_grad[key]), err_msg=key)


def test_optimize_equals_cli_bit_for_bit(case, humanoid, tmp_path):
    name, motion, config, weights = case
    cli_out, cli_summary = tmp_path / "cli.pkl", tmp_path / "cli.json"
    run_cli("optimize", "--char", HUMANOID, "--motion", motion, "--config", config,
            "--set", "num_iters=%d" % ITERS, "--out", str(cli_out), "--summary", str(cli_summary), "-q")
    clip = motionopt.read_motion(motion, humanoid)
    result = motionopt.optimize(humanoid, clip, num_iters=ITERS, **weights)
    assert result.iterations == ITERS and result.termination == "max_iterations"
    py_out = tmp_path / "py.pkl"
    motionopt.write_motion(str(py_out), result.motion_file, humanoid)
    assert py_out.read_bytes() == cli_out.read_bytes(), name

    summary = json.loads(cli_summary.read_text())
    assert result.before == summary["before"]
    assert result.after == summary["after"]
    # The motion in memory (float64) is what the file holds before float32 rounding.
    written = motionopt.read_motion(str(cli_out), humanoid).motion
    np.testing.assert_array_equal(result.motion.root_pos.astype(np.float32), written.root_pos)


def test_contact_and_optimizer_keys_equal_cli_bit_for_bit(humanoid, tmp_path):
    """The keys both build their options from (experiments/app/optimization_options.h) reach a
    Python run as they reach the command line: the plant contact model, the label clean-up and
    L-BFGS (its iterations and evaluations reported, not Adam's)."""
    motion, config = os.path.join(case_dir("sfu"), "input.pkl"), os.path.join(case_dir("sfu"), "weights.yaml")
    weights = load_weights("sfu")
    weights.pop("num_iters")
    keys = dict(contact_model="plant", contact_gap_fill=3, min_contact_run=2)
    sets = [a for k, v in keys.items() for a in ("--set", "%s=%s" % (k, v))]
    cli = json.loads(run_cli("eval", "--char", HUMANOID, "--motion", motion, "--config", config, *sets))
    cli.pop("metrics")
    clip = motionopt.read_motion(motion, humanoid)
    ours = motionopt.evaluate(humanoid, clip, **keys, **weights)
    assert "PLANT_LOSS" in ours and ours == cli

    cli_out, cli_summary = tmp_path / "cli.pkl", tmp_path / "cli.json"
    run_cli("optimize", "--char", HUMANOID, "--motion", motion, "--config", config, *sets,
            "--set", "optimizer=lbfgs", "--set", "num_iters=5", "--out", str(cli_out),
            "--summary", str(cli_summary), "-q")
    summary = json.loads(cli_summary.read_text())
    result = motionopt.optimize(humanoid, clip, optimizer="lbfgs", num_iters=5, **keys, **weights)
    assert result.iterations == summary["iterations"] > 0
    assert result.evaluations == summary["evaluations"] >= result.iterations
    assert result.termination in ("max_iterations", "converged")
    assert result.after == summary["after"]
    py_out = tmp_path / "py.pkl"
    motionopt.write_motion(str(py_out), result.motion_file, humanoid)
    assert py_out.read_bytes() == cli_out.read_bytes()


def test_float32_and_strided_inputs_read_in_place(humanoid):
    clip = motionopt.read_motion(os.path.join(case_dir("sfu"), "input.pkl"), humanoid)
    m = clip.motion
    ref = motionopt.fk(humanoid, m)
    # float32 arrays and a non-contiguous view give the same frames as float64 copies.
    wide = np.zeros((m.num_frames, 6))
    wide[:, ::2] = m.root_pos
    again = motionopt.Motion(wide[:, ::2], m.root_rot.astype(np.float64), m.joint_rot, m.contacts, fps=m.fps)
    np.testing.assert_array_equal(motionopt.fk(humanoid, again)[0], ref[0])
    as32 = motionopt.Motion(m.root_pos.astype(np.float32), m.root_rot.astype(np.float32),
                            m.joint_rot.astype(np.float32), m.contacts.astype(np.float32))
    np.testing.assert_allclose(motionopt.fk(humanoid, as32)[0], ref[0], atol=1e-5)
    # params round trip and fk of params equal fk of the frames.
    p = motionopt.params(humanoid, m)
    np.testing.assert_allclose(motionopt.fk(humanoid, p)[0], ref[0], atol=1e-9)


def test_evaluate_params_and_simplified(humanoid):
    clip = motionopt.read_motion(os.path.join(case_dir("sfu"), "input.pkl"), humanoid)
    p = motionopt.params(humanoid, clip)
    by_params = motionopt.evaluate(humanoid, p, source=clip)
    assert by_params == motionopt.evaluate(humanoid, clip)
    simple = motionopt.evaluate(humanoid, clip, simplified=True)
    assert set(simple) == {"ROOT_POS_LOSS", "ROOT_ROT_LOSS", "JOINT_ROT_LOSS", "JERK_SIMPLE_LOSS",
                           "JOINT_LIMIT_LOSS", "TOTAL"}
    shifted = (p[0] + 0.01, p[1], p[2])
    assert motionopt.evaluate(humanoid, shifted, source=clip, simplified=True)["ROOT_POS_LOSS"] > 0


def test_callback_sees_every_iteration_and_can_stop(humanoid):
    clip = motionopt.read_motion(os.path.join(case_dir("sfu"), "input.pkl"), humanoid)
    seen = []

    def callback(iteration, losses, seconds):
        seen.append((iteration, losses["TOTAL"]))
        return iteration < 4

    result = motionopt.optimize(humanoid, clip, num_iters=50, callback=callback)
    assert [i for i, _ in seen] == [0, 1, 2, 3, 4]
    assert result.termination == "stopped"
    assert seen[0][1] == result.before["TOTAL"]


def test_callback_exception_propagates(humanoid):
    clip = motionopt.read_motion(os.path.join(case_dir("sfu"), "input.pkl"), humanoid)

    def callback(iteration, losses, seconds):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        motionopt.optimize(humanoid, clip, num_iters=5, callback=callback)


def test_ctrl_c_stops_a_run_with_keyboard_interrupt(humanoid):
    clip = motionopt.read_motion(os.path.join(case_dir("sfu"), "input.pkl"), humanoid)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        # ~10 minutes of iterations if nothing stopped it.
        with pytest.raises(KeyboardInterrupt):
            motionopt.optimize(humanoid, clip, num_iters=2_000_000)
    finally:
        timer.cancel()
    # The interpreter and the module still work afterwards.
    assert motionopt.optimize(humanoid, clip, num_iters=2).iterations == 2


def test_constraints_equal_cli(humanoid, tmp_path):
    motion = os.path.join(case_dir("sfu"), "input.pkl")
    out = tmp_path / "c.json"
    run_cli("constraints", "--char", HUMANOID, "--motion", motion, "--projection", "parc", "--out", str(out))
    cli = json.loads(out.read_text())
    ours = motionopt.constraints(humanoid, motionopt.read_motion(motion, humanoid), projection="parc")
    assert len(ours) == len(cli) == humanoid.num_bodies
    for body_ours, body_cli in zip(ours, cli):
        assert [(c.start_frame, c.end_frame) for c in body_ours] == \
               [(c["start_frame"], c["end_frame"]) for c in body_cli]
        for c, d in zip(body_ours, body_cli):
            np.testing.assert_array_equal(c.point, d["point"])


def test_terrain_kinds_and_backends(tmp_path):
    hf = np.zeros((20, 30), dtype=np.float32)
    hf[5:10, 5:10] = 0.5
    t = motionopt.Terrain.heightfield(hf, (-1.0, -1.5), 0.1)
    assert t.kind == "heightfield" and t.backend == "heightfield"
    # Above flat ground far from the block; inside the block, 0.25 m from its top and sides.
    phi, grad = t.signed_distance([[0.5, 1.0, 1.0], [-0.3, -0.8, 0.25]], gradient=True)
    np.testing.assert_allclose(phi, [1.0, -0.25], atol=1e-12)
    np.testing.assert_allclose(grad[0], [0, 0, 1], atol=1e-12)
    emb = motionopt.Terrain.heightfield(hf, (-1.0, -1.5), 0.1, backend="embree")
    np.testing.assert_allclose(emb.signed_distance([[0.5, 1.0, 1.0]]), [1.0], atol=1e-9)
    # A closed box mesh from arrays, and the same written as an OBJ file.
    v = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=np.float64)
    f = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    box = motionopt.Terrain.mesh(v, f, backend="embree")
    assert box.kind == "mesh"
    np.testing.assert_allclose(box.signed_distance([[0.5, 0.5, 2.0], [0.5, 0.5, 0.9]]), [1.0, -0.1], atol=1e-9)
    obj = tmp_path / "box.obj"
    obj.write_text("".join("v %g %g %g\n" % tuple(p) for p in v) + "".join("f %d %d %d\n" % tuple(t + 1) for t in f))
    from_file = motionopt.Terrain.mesh(str(obj), backend="mesh-exact")
    np.testing.assert_allclose(from_file.signed_distance([[0.5, 0.5, 2.0]]), [1.0], atol=1e-9)
    vdb = motionopt.Terrain.file(str(obj), backend="vdb", voxel_size=0.05, exterior_band=0.2, interior_band=0.2)
    assert vdb.backend == "vdb"
    np.testing.assert_allclose(vdb.signed_distance([[0.5, 0.5, 1.1]]), [0.1], atol=0.02)
    from_ms = motionopt.Terrain.file(os.path.join(case_dir("sfu"), "input.pkl"))
    assert from_ms.kind == "heightfield"


def test_write_motion_round_trip(humanoid, tmp_path):
    clip = motionopt.read_motion(os.path.join(case_dir("sfu"), "input.pkl"), humanoid)
    out = tmp_path / "again.json"
    motionopt.write_motion(str(out), clip, humanoid)
    again = motionopt.read_motion(str(out), humanoid)
    np.testing.assert_array_equal(again.motion.root_pos, clip.motion.root_pos)
    assert len(again.body_constraints) == humanoid.num_bodies
    with pytest.raises(Exception, match="overwrit|refus|input"):
        motionopt.write_motion(clip.path, clip, humanoid)

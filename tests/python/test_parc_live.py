"""motionopt.parc against PARC's own Python (imported from the shared folder, never copied),
on PARC's objects built by PARC's own loaders, for both shared cases:
- the loss equals PARC's per term within 1e-4 relative or 1e-6 absolute, or, where PARC's
  float32 itself is no more exact than that, equally close to PARC's own code run on float64
  copies of the same inputs (PENETRATION at teaser's optimum: PARC float32 0.00216818,
  float64 0.00217118, ours 0.00217117); its gradient reaches the tensors through autograd;
- motion_contact_optimization returns PARC's MotionFrames, which PARC's own loss scores at
  most 1.01 times PARC's own result after the same iterations (live for a few iterations,
  and against the case's reference result after its num_iters);
- compute_approx_body_constraints gives PARC's frames, points within 1 cm (parc projection).
Skips (with the reason) only where torch is missing."""
import json
import os

import numpy as np
import pytest

import motionopt
import motionopt.parc as mparc
import parc_float64
from conftest import CASES, HUMANOID, case_dir, import_parc, load_weights

SAMPLES = dict(sphere_num_subdivisions=0, box_num_slices=2, box_dim_x=3, box_dim_y=6,
               capsule_num_circle_points=4, capsule_num_sphere_subdivisons=0,
               capsule_num_cylinder_slices=4)
LIVE_ITERS = 10


@pytest.fixture(scope="module")
def P():
    return import_parc()


class Case:
    pass


_cases = {}


def load_case(P, name):
    import torch
    if name in _cases:
        return _cases[name]
    c = Case()
    c.name = name
    ms = P["file_io"].load_ms_file(os.path.join(case_dir(name), "input.pkl"))
    c.src = P["motion_util"].MotionFrames.from_ms_motion_data(ms.motion_data)
    c.terrain = P["terrain_util"].SubTerrain.from_ms_terrain_data(ms.terrain_data, device="cpu")
    c.cm = P["kcm"].KinCharModel("cpu")
    c.cm.load_char_file(HUMANOID)
    c.body_points = P["geom_util"].get_char_point_samples(c.cm, **SAMPLES)
    # PARC's constraints for this input as its reference run computed them (misc_data).
    c.bc = []
    for body in ms.misc_data["opt:body_constraints"]:
        lst = []
        for d in body:
            bc = P["moopt"].BodyConstraint()
            bc.start_frame_idx = int(d["start_frame_idx"])
            bc.end_frame_idx = int(d["end_frame_idx"])
            bc.constraint_point = torch.as_tensor(np.asarray(d["constraint_point"]), dtype=torch.float32)
            lst.append(bc)
        c.bc.append(lst)
    weights = load_weights(name)
    c.iters, c.step = weights.pop("num_iters"), weights.pop("step_size")
    c.weights = weights
    opt = P["file_io"].load_ms_file(os.path.join(case_dir(name), "parc_opt.pkl"))
    c.parc_opt = P["motion_util"].MotionFrames.from_ms_motion_data(opt.motion_data)
    _cases[name] = c
    return c


def loss_args(P, c, tgt, requires_grad=False):
    import torch
    cm, src, tu = c.cm, c.src, P["torch_util"]
    sbp, sbr = cm.forward_kinematics(src.root_pos, src.root_rot, src.joint_rot)
    return dict(
        tgt_root_pos=tgt.root_pos.clone().requires_grad_(requires_grad),
        tgt_root_rot=tu.quat_to_exp_map(tgt.root_rot).clone().requires_grad_(requires_grad),
        tgt_joint_dof=cm.rot_to_dof(tgt.joint_rot).clone().requires_grad_(requires_grad),
        src_root_pos=src.root_pos, src_root_rot_quat=src.root_rot, src_joint_rot=src.joint_rot,
        src_body_vels=sbp[1:] - sbp[:-1], src_body_rot_vels=tu.quat_diff_angle(sbr[1:], sbr[:-1]),
        contacts=src.contacts, terrain=c.terrain, body_points=c.body_points, char_model=cm,
        body_constraints=c.bc, **c.weights)


def parc_total(P, c, frames):
    import torch
    with torch.no_grad():
        loss, _ = P["moopt"].motion_terrain_contact_loss_localized(**loss_args(P, c, frames))
    return float(loss)


def case_in_float64(P, c):
    """c's PARC objects as float64 copies (the float32 originals untouched), for loss_args."""
    if not hasattr(c, "float64"):
        d = Case()
        d.cm = parc_float64.char_model_in_float64(c.cm)
        d.src = parc_float64.frames_in_float64(P["motion_util"], c.src)
        d.terrain = parc_float64.doubled(c.terrain)
        d.body_points = [p.double() for p in c.body_points]
        d.bc = parc_float64.constraints_in_float64(c.bc)
        d.weights = c.weights
        c.float64 = d
    return c.float64


def expect_terms_equal(ours, theirs, what, theirs64=None):
    """Each term within 1e-4 relative (or 1e-6 absolute) of PARC's; where given, a term beyond
    that may instead be as close to PARC's own code run on float64 copies of the inputs
    (theirs64), which tells PARC's float32 rounding from our error. A wrong term still fails:
    it would be beyond 1e-4 relative and 1e-6 absolute of both of PARC's evaluations of the
    same function (teaser's PENETRATION times 1.0014 fails; 1e-6 absolute is 4.6e-4 of it)."""
    assert {k.name for k in ours} == {k.name for k in theirs}, what
    by_name = {k.name: v for k, v in theirs.items()}
    by_name64 = {k.name: float(v) for k, v in theirs64.items()} if theirs64 is not None else {}
    close = lambda x, ref: abs(x - ref) <= 1e-4 * abs(ref) or abs(x - ref) <= 1e-6
    rel = lambda x, ref: abs(x - ref) / max(abs(ref), 1e-30)
    for key, value in ours.items():
        expected = by_name[key.name]
        strict = close(value, expected)
        line = "%s %s: ours %.9g PARC %.9g rel %.2e" % (what, key.name, value, expected, rel(value, expected))
        if key.name in by_name64:
            e64 = by_name64[key.name]
            line += ", PARC in float64 %.9g rel %.2e%s" % (
                e64, rel(value, e64), "" if strict else " (beyond 1e-4 of PARC's float32)")
        print(line)
        assert strict or (key.name in by_name64 and close(value, by_name64[key.name])), (
            what, key.name, value, expected, by_name64.get(key.name))


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("at", ["src", "parc_opt"])
def test_loss_equals_parc_per_term(P, name, at):
    import torch
    c = load_case(P, name)
    tgt = c.src if at == "src" else c.parc_opt
    args = loss_args(P, c, tgt)
    ours_total, ours = mparc.motion_terrain_contact_loss(**args)
    with torch.no_grad():
        parc_total_, theirs = P["moopt"].motion_terrain_contact_loss_localized(**args)
    assert isinstance(ours_total, torch.Tensor) and ours_total.dtype == torch.float32
    assert all(isinstance(k, mparc.LossType) for k in ours)
    c64 = case_in_float64(P, c)
    with torch.no_grad():
        _, theirs64 = P["moopt"].motion_terrain_contact_loss_localized(
            **loss_args(P, c64, parc_float64.frames_in_float64(P["motion_util"], tgt)))
    expect_terms_equal(ours, theirs, "%s %s" % (name, at), theirs64)
    assert abs(float(ours_total) - float(parc_total_)) <= 1e-4 * abs(float(parc_total_))
    loc_total, loc = mparc.motion_terrain_contact_loss_localized(**args)
    assert float(loc_total) == float(ours_total) and loc == ours
    if name == "sfu":  # PARC's unlocalized SDF is brute force: only the small terrain fits
        with torch.no_grad():
            _, full = P["moopt"].motion_terrain_contact_loss(**args)
        expect_terms_equal(ours, full, "%s %s unlocalized" % (name, at))


@pytest.mark.parametrize("name", CASES)
def test_loss_gradient_backpropagates_like_parc(P, name):
    c = load_case(P, name)
    ours_args = loss_args(P, c, c.src, requires_grad=True)
    parc_args = loss_args(P, c, c.src, requires_grad=True)
    mparc.motion_terrain_contact_loss(**ours_args)[0].backward()
    P["moopt"].motion_terrain_contact_loss_localized(**parc_args)[0].backward()
    for key in ("tgt_root_pos", "tgt_root_rot", "tgt_joint_dof"):
        a = ours_args[key].grad.double().numpy().ravel()
        b = parc_args[key].grad.double().numpy().ravel()
        cosine = a @ b / (np.linalg.norm(a) * np.linalg.norm(b))
        rel = np.linalg.norm(a - b) / np.linalg.norm(b)
        print("%s grad %s: cosine %.8f rel %.2e" % (name, key, cosine, rel))
        assert cosine >= 0.9999 and rel <= 1e-3, key


def optimize_ours(P, c, iters):
    return mparc.motion_contact_optimization(
        c.src, c.body_points, c.terrain, c.cm, iters, c.step, body_constraints=c.bc,
        exp_name="test", use_wandb=False, log_file=None, **c.weights)


@pytest.mark.parametrize("name", CASES)
def test_optimization_scores_like_parc_after_its_reference_iterations(P, name):
    import torch
    c = load_case(P, name)
    ours = optimize_ours(P, c, c.iters)
    assert type(ours) is type(c.src)
    for field in ("root_pos", "root_rot", "joint_rot", "contacts"):
        value = getattr(ours, field)
        assert isinstance(value, torch.Tensor) and value.dtype == torch.float32, field
        assert value.shape == getattr(c.src, field).shape, field
    ours_total, theirs_total = parc_total(P, c, ours), parc_total(P, c, c.parc_opt)
    print("%s after %d iterations, PARC's loss: ours %.6g, PARC's result %.6g" %
          (name, c.iters, ours_total, theirs_total))
    assert ours_total <= 1.01 * theirs_total


@pytest.mark.parametrize("name", CASES)
def test_optimization_scores_like_parc_live(P, name):
    c = load_case(P, name)
    theirs = P["moopt"].motion_contact_optimization(
        c.src, c.body_points, c.terrain, c.cm, LIVE_ITERS, c.step, body_constraints=c.bc,
        exp_name="test", use_wandb=False, log_file=None, **c.weights)
    ours = optimize_ours(P, c, LIVE_ITERS)
    ours_total, theirs_total = parc_total(P, c, ours), parc_total(P, c, theirs)
    print("%s after %d iterations, PARC's loss: ours %.6g, PARC's %.6g" %
          (name, LIVE_ITERS, ours_total, theirs_total))
    assert ours_total <= 1.01 * theirs_total


def expect_constraints_match(ours, theirs_frames_points, what):
    assert len(ours) == len(theirs_frames_points), what
    for b, (mine, ref) in enumerate(zip(ours, theirs_frames_points)):
        assert [(x.start_frame_idx, x.end_frame_idx) for x in mine] == [(s, e) for s, e, _ in ref], (what, b)
        for x, (_, _, point) in zip(mine, ref):
            dist = float(np.linalg.norm(x.constraint_point.double().numpy() - np.asarray(point, dtype=np.float64)))
            assert dist <= 0.01, (what, b, dist)


def test_constraints_equal_parc_live_sfu(P):
    import torch
    c = load_case(P, "sfu")
    s = c.src
    theirs = P["moopt"].compute_approx_body_constraints(s.root_pos, s.root_rot, s.joint_rot, s.contacts, c.cm, c.terrain)
    ours = mparc.compute_approx_body_constraints(s.root_pos, s.root_rot, s.joint_rot, s.contacts, c.cm, c.terrain)
    assert sum(len(b) for b in ours) > 0
    assert all(isinstance(x.constraint_point, torch.Tensor) for b in ours for x in b)
    expect_constraints_match(ours, [[(x.start_frame_idx, x.end_frame_idx, x.constraint_point.double().numpy())
                                     for x in b] for b in theirs], "sfu live")


@pytest.mark.parametrize("name", CASES)
def test_constraints_equal_parc_reference(P, name):
    # constraints.json: PARC's compute_approx_body_constraints on this input (its reference run).
    c = load_case(P, name)
    s = c.src
    with open(os.path.join(case_dir(name), "constraints.json")) as f:
        ref = json.load(f)
    ours = mparc.compute_approx_body_constraints(s.root_pos, s.root_rot, s.joint_rot, s.contacts, c.cm, c.terrain)
    expect_constraints_match(ours, [[(d["start_frame"], d["end_frame"], d["point"]) for d in b] for b in ref], name)


def test_simplified_loss_and_optimization_equal_parc(P):
    import torch
    c = load_case(P, "sfu")
    args = loss_args(P, c, c.parc_opt)
    keep = ("tgt_root_pos", "tgt_root_rot", "tgt_joint_dof", "src_root_pos", "src_root_rot_quat",
            "src_joint_rot", "char_model", "w_root_pos", "w_root_rot", "w_joint_rot", "w_jerk")
    simple = {k: args[k] for k in keep}
    ours_total, ours = mparc.simplified_motion_loss(**simple)
    with torch.no_grad():
        theirs_total, theirs = P["moopt"].simplified_motion_loss(**simple)
    expect_terms_equal(ours, theirs, "sfu simplified")
    w = {k: c.weights[k] for k in ("w_root_pos", "w_root_rot", "w_joint_rot", "w_jerk")}
    theirs_frames = P["moopt"].simplified_motion_optimization(c.parc_opt, c.cm, LIVE_ITERS, c.step, **w)
    ours_frames = mparc.simplified_motion_optimization(c.parc_opt, c.cm, LIVE_ITERS, c.step, **w)
    for field in ("root_pos", "root_rot", "joint_rot"):
        np.testing.assert_allclose(getattr(ours_frames, field).numpy(), getattr(theirs_frames, field).numpy(), atol=2e-5)


def test_kin_char_model_becomes_the_same_character(P):
    c = load_case(P, "sfu")
    converted = mparc._character(c.cm)
    direct = motionopt.Character(HUMANOID)
    assert converted.body_names == direct.body_names and converted.num_dofs == direct.num_dofs
    clip = motionopt.read_motion(os.path.join(case_dir("sfu"), "input.pkl"), direct)
    np.testing.assert_allclose(motionopt.fk(converted, clip.motion)[0], motionopt.fk(direct, clip.motion)[0], atol=1e-6)
    assert mparc._character(c.cm) is converted  # cached while unchanged

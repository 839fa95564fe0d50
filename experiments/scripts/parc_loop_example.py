"""A PARC-style augmentation loop over clips with motionopt as PARC's optimizer.

PARC's dataset loop loads each clip with its own loaders, computes body constraints, runs
motion_contact_optimization and saves the result. Switching it to motionopt is the one import
below; everything else is PARC's code and PARC's objects.

  PYTHONPATH=build/python /usr/bin/python3 experiments/scripts/parc_loop_example.py \
      --out-dir /tmp/parc_loop ../shared/parc/cases/*/input.pkl

PARC's modules come from --parc-src (default $MOTIONOPT_SHARED_DIR/parc/python, else
../shared/parc/python beside the checkout: PARC's own Python, with its two stubs), the
character from --char (default PARC's humanoid beside it).
"""
import argparse
import contextlib
import io
import os
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
shared = os.environ.get("MOTIONOPT_SHARED_DIR") or os.path.join(here, "..", "..", "..", "shared")
ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("clips", nargs="+", help="PARC ms .pkl files (motion + terrain_data)")
ap.add_argument("--out-dir", required=True)
ap.add_argument("--parc-src", default=os.path.join(shared, "parc", "python"))
ap.add_argument("--char", default=os.path.join(shared, "parc", "humanoid.xml"))
ap.add_argument("--num-iters", type=int, default=1000)
ap.add_argument("--step-size", type=float, default=0.001)
args = ap.parse_args()
sys.path[:0] = [args.parc_src, os.path.join(args.parc_src, "stubs")]

import parc.anim.kin_char_model as kin_char_model  # noqa: E402
import parc.util.file_io as file_io  # noqa: E402
import parc.util.geom_util as geom_util  # noqa: E402
import parc.util.motion_util as motion_util  # noqa: E402
import parc.util.terrain_util as terrain_util  # noqa: E402
import parc.util.torch_util as torch_util  # noqa: E402

# The one change: PARC's loop imported parc.motion_synthesis.motion_opt.motion_optimization.
import motionopt.parc as motion_optimization  # noqa: E402

WEIGHTS = dict(w_root_pos=1.0, w_root_rot=10.0, w_joint_rot=1.0, w_smoothness=10.0,
               w_penetration=100.0, w_contact=100.0, w_sliding=1000.0, w_body_constraints=500.0,
               w_jerk=1.0, max_jerk=1000.0)


def total_loss(frames, src, terrain, body_constraints):
    """PARC's weighted total of `frames` against the source clip."""
    loss, _ = motion_optimization.motion_terrain_contact_loss(
        frames.root_pos, torch_util.quat_to_exp_map(frames.root_rot),
        char_model.rot_to_dof(frames.joint_rot), src.root_pos, src.root_rot, src.joint_rot,
        None, None, src.contacts, terrain, body_points, char_model,
        body_constraints=body_constraints, **WEIGHTS)
    return float(loss)


char_model = kin_char_model.KinCharModel("cpu")
with contextlib.redirect_stdout(io.StringIO()):  # PARC's loader prints "No assets found..."
    char_model.load_char_file(args.char)
body_points = geom_util.get_char_point_samples(
    char_model, sphere_num_subdivisions=0, box_num_slices=2, box_dim_x=3, box_dim_y=6,
    capsule_num_circle_points=4, capsule_num_sphere_subdivisons=0, capsule_num_cylinder_slices=4)
os.makedirs(args.out_dir, exist_ok=True)

for i, path in enumerate(args.clips):
    ms = file_io.load_ms_file(path)
    src = motion_util.MotionFrames.from_ms_motion_data(ms.motion_data)
    terrain = terrain_util.SubTerrain.from_ms_terrain_data(ms.terrain_data, device="cpu")
    body_constraints = motion_optimization.compute_approx_body_constraints(
        src.root_pos, src.root_rot, src.joint_rot, src.contacts, char_model, terrain)

    start = time.perf_counter()
    opt = motion_optimization.motion_contact_optimization(
        src, body_points, terrain, char_model, args.num_iters, args.step_size,
        body_constraints=body_constraints, exp_name=os.path.basename(path), use_wandb=False,
        log_file=None, **WEIGHTS)
    seconds = time.perf_counter() - start

    stem = os.path.splitext(os.path.basename(path))[0]
    if stem == "input":  # the shared cases: name the result after the case folder
        stem = os.path.basename(os.path.dirname(os.path.abspath(path)))
    out = os.path.join(args.out_dir, stem + "_opt.pkl")
    md = file_io.MSMotionData(root_pos=opt.root_pos.numpy(), root_rot=opt.root_rot.numpy(),
                              joint_rot=opt.joint_rot.numpy(), body_contacts=opt.contacts.numpy(),
                              fps=ms.motion_data.fps, loop_mode="CLAMP")
    file_io.save_ms_file(file_io.MSFileData(motion_data=md, terrain_data=ms.terrain_data, misc_data=None), out)
    print("[%d/%d] %s: TOTAL %.4g -> %.4g in %.2f s (%d iterations) -> %s" % (
        i + 1, len(args.clips), path, total_loss(src, src, terrain, body_constraints),
        total_loss(opt, src, terrain, body_constraints), seconds, args.num_iters, out))

"""Seconds per iteration of PARC's own motion_contact_optimization (PyTorch, CPU) and of
motionopt.parc's, side by side in one run, on each shared PARC case. Prints, asserts nothing.

  PYTHONPATH=build/python /usr/bin/python3 benchmarks/python/parc_speed.py \
      [--shared ../shared] [--parc-iters 20] [--ours-iters 200] [--threads N]

PARC's modules are imported from <shared>/parc/python (never copied); both get the same
inputs, built by PARC's loaders (motion, SubTerrain, KinCharModel, body points, constraints).
"""
import argparse
import contextlib
import io
import os
import sys
import time


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--shared", default=os.path.join(here, "..", "..", "..", "shared"))
    ap.add_argument("--cases", nargs="*", default=["teaser", "sfu"])
    ap.add_argument("--parc-iters", type=int, default=20)
    ap.add_argument("--ours-iters", type=int, default=200)
    ap.add_argument("--threads", type=int, default=os.cpu_count(),
                    help="torch's threads (default: every core, as motionopt uses)")
    a = ap.parse_args()

    parc_src = os.path.join(a.shared, "parc", "python")
    sys.path[:0] = [parc_src, os.path.join(parc_src, "stubs")]
    import torch
    import parc.anim.kin_char_model as kcm
    import parc.motion_synthesis.motion_opt.motion_optimization as moopt
    import parc.util.file_io as file_io
    import parc.util.geom_util as geom_util
    import parc.util.motion_util as motion_util
    import parc.util.terrain_util as terrain_util
    import yaml

    import motionopt.parc as ours

    torch.set_num_threads(a.threads)
    print("threads: torch %d, motionopt all %d cores" % (torch.get_num_threads(), os.cpu_count()))
    print("%-8s %7s %7s | %-16s %-16s %8s" % ("case", "frames", "points", "PARC s/iter", "motionopt s/iter", "speedup"))
    for name in a.cases:
        case = os.path.join(a.shared, "parc", "cases", name)
        ms = file_io.load_ms_file(os.path.join(case, "input.pkl"))
        src = motion_util.MotionFrames.from_ms_motion_data(ms.motion_data)
        terrain = terrain_util.SubTerrain.from_ms_terrain_data(ms.terrain_data, device="cpu")
        cm = kcm.KinCharModel("cpu")
        with contextlib.redirect_stdout(io.StringIO()):
            cm.load_char_file(os.path.join(a.shared, "parc", "humanoid.xml"))
        body_points = geom_util.get_char_point_samples(
            cm, sphere_num_subdivisions=0, box_num_slices=2, box_dim_x=3, box_dim_y=6,
            capsule_num_circle_points=4, capsule_num_sphere_subdivisons=0, capsule_num_cylinder_slices=4)
        bc = ours.compute_approx_body_constraints(src.root_pos, src.root_rot, src.joint_rot,
                                                  src.contacts, cm, terrain)
        with open(os.path.join(case, "weights.yaml")) as f:
            w = yaml.safe_load(f)
        w.pop("num_iters")
        step = w.pop("step_size")
        common = dict(body_constraints=bc, exp_name=name, use_wandb=False, log_file=None, **w)

        t0 = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()):  # PARC's log table every 25 iterations
            moopt.motion_contact_optimization(src, body_points, terrain, cm, a.parc_iters, step, **common)
        parc_s = (time.perf_counter() - t0) / a.parc_iters
        t0 = time.perf_counter()
        ours.motion_contact_optimization(src, body_points, terrain, cm, a.ours_iters, step, **common)
        ours_s = (time.perf_counter() - t0) / a.ours_iters
        print("%-8s %7d %7d | %-16.5f %-16.6f %7.0fx" % (
            name, src.root_pos.shape[0], sum(int(p.shape[0]) for p in body_points), parc_s, ours_s,
            parc_s / ours_s))


if __name__ == "__main__":
    main()

"""Where PARC's terms and ours differ, measured: PARC's loss in its float32, PARC's own code run
on float64 copies of the same inputs, and motionopt.parc's (float64 inside), on each shared
case at its input and at PARC's result. Then, for PENETRATION, PARC's heightfield SDF in
float32 and float64 on the same world points, with its air columns topped at +10 m (PARC's
base_z = -10) and just above the terrain. Prints, asserts nothing.

  PYTHONPATH=build/python /usr/bin/python3 experiments/scripts/parc_float32_terms.py \
      [--shared ../shared] [--cases teaser sfu]
"""
import argparse
import contextlib
import io
import os
import sys

import numpy as np


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--shared", default=os.environ.get("MOTIONOPT_SHARED_DIR") or
                    os.path.join(here, "..", "..", "..", "shared"))
    ap.add_argument("--cases", nargs="*", default=["teaser", "sfu"])
    a = ap.parse_args()
    parc_src = os.path.join(a.shared, "parc", "python")
    sys.path[:0] = [parc_src, os.path.join(parc_src, "stubs")]
    import torch
    import yaml
    import parc.anim.kin_char_model as kcm
    import parc.motion_synthesis.motion_opt.motion_optimization as moopt
    import parc.util.file_io as file_io
    import parc.util.geom_util as geom_util
    import parc.util.motion_util as motion_util
    import parc.util.terrain_util as terrain_util
    import parc.util.torch_util as tu

    import motionopt
    import motionopt.parc as ours
    sys.path.insert(0, os.path.join(here, "..", "..", "tests", "python"))
    from parc_float64 import char_model_in_float64, doubled, frames_in_float64

    def load(name, dtype):
        case = os.path.join(a.shared, "parc", "cases", name)
        ms = file_io.load_ms_file(os.path.join(case, "input.pkl"))
        c = dict(src=motion_util.MotionFrames.from_ms_motion_data(ms.motion_data),
                 terrain=terrain_util.SubTerrain.from_ms_terrain_data(ms.terrain_data, device="cpu"))
        c["opt"] = motion_util.MotionFrames.from_ms_motion_data(
            file_io.load_ms_file(os.path.join(case, "parc_opt.pkl")).motion_data)
        cm = kcm.KinCharModel("cpu")
        with contextlib.redirect_stdout(io.StringIO()):
            cm.load_char_file(os.path.join(a.shared, "parc", "humanoid.xml"))
        c["points"] = geom_util.get_char_point_samples(
            cm, sphere_num_subdivisions=0, box_num_slices=2, box_dim_x=3, box_dim_y=6,
            capsule_num_circle_points=4, capsule_num_sphere_subdivisons=0, capsule_num_cylinder_slices=4)
        c["bc"] = []
        for body in ms.misc_data["opt:body_constraints"]:  # PARC's own, as its run computed them
            lst = []
            for d in body:
                bc = moopt.BodyConstraint()
                bc.start_frame_idx, bc.end_frame_idx = int(d["start_frame_idx"]), int(d["end_frame_idx"])
                bc.constraint_point = torch.as_tensor(np.asarray(d["constraint_point"]), dtype=dtype)
                lst.append(bc)
            c["bc"].append(lst)
        with open(os.path.join(case, "weights.yaml")) as f:
            w = yaml.safe_load(f)
        for k in ("num_iters", "step_size"):
            w.pop(k)
        c["weights"] = w
        if dtype == torch.float64:
            cm = char_model_in_float64(cm)
            c["terrain"] = doubled(c["terrain"])
            c["points"] = [p.double() for p in c["points"]]
            c["src"], c["opt"] = frames_in_float64(motion_util, c["src"]), frames_in_float64(motion_util, c["opt"])
        c["cm"] = cm
        return c

    def loss_args(c, tgt):
        cm, src = c["cm"], c["src"]
        sbp, sbr = cm.forward_kinematics(src.root_pos, src.root_rot, src.joint_rot)
        return dict(tgt_root_pos=tgt.root_pos, tgt_root_rot=tu.quat_to_exp_map(tgt.root_rot),
                    tgt_joint_dof=cm.rot_to_dof(tgt.joint_rot), src_root_pos=src.root_pos,
                    src_root_rot_quat=src.root_rot, src_joint_rot=src.joint_rot,
                    src_body_vels=sbp[1:] - sbp[:-1],
                    src_body_rot_vels=tu.quat_diff_angle(sbr[1:], sbr[:-1]), contacts=src.contacts,
                    terrain=c["terrain"], body_points=c["points"], char_model=cm,
                    body_constraints=c["bc"], **c["weights"])

    def world_points(c, m):
        bp, br = c["cm"].forward_kinematics(m.root_pos, m.root_rot, m.joint_rot)
        return torch.cat([tu.quat_rotate(br[:, b].unsqueeze(1), c["points"][b].unsqueeze(0)) +
                          bp[:, b].unsqueeze(1) for b in range(c["cm"].get_num_bodies())], dim=1)

    def parc_penetration(points, terrain, base_z):
        n = points.shape[0]
        phi = terrain_util.points_hf_sdf(points, terrain.hf.unsqueeze(0).expand(n, -1, -1),
                                         terrain.min_point.unsqueeze(0).expand(n, -1),
                                         terrain.dxdy, base_z=base_z, inverted=True)
        return float(torch.sum(-torch.clamp(phi, max=0.0)))

    rel = lambda x, ref: abs(x - ref) / max(abs(ref), 1e-30)
    with torch.no_grad():
        for name in a.cases:
            c32, c64 = load(name, torch.float32), load(name, torch.float64)
            for at in ("src", "opt"):
                _, p32 = moopt.motion_terrain_contact_loss_localized(**loss_args(c32, c32[at]))
                _, p64 = moopt.motion_terrain_contact_loss_localized(**loss_args(c64, c64[at]))
                _, mo = ours.motion_terrain_contact_loss(**loss_args(c32, c32[at]))
                mo = {k.name: v for k, v in mo.items()}
                print("%s at %s:" % (name, "the input" if at == "src" else "PARC's result"))
                print("  %-21s %15s %15s %15s %11s %11s" % ("term", "PARC float32", "PARC float64",
                                                          "motionopt", "ours/P32-1", "ours/P64-1"))
                for k in p32:
                    v32, v64, vo = float(p32[k]), float(p64[k]), mo[k.name]
                    print("  %-21s %15.9g %15.9g %15.9g %11.1e %11.1e" % (
                        k.name, v32, v64, vo, rel(vo, v32), rel(vo, v64)))
            # PENETRATION at PARC's result: PARC's float32 FK alone, through an exact float64 SDF.
            t = c64["terrain"]
            exact = motionopt.Terrain.heightfield(t.hf.numpy(), tuple(float(x) for x in t.min_point),
                                                  float(t.dxdy[0]))
            for label, case in (("float32", c32), ("float64", c64)):
                phi = exact.signed_distance(world_points(case, case["opt"]).reshape(-1, 3).double().numpy())
                print("  PENETRATION at PARC's result, motionopt's exact SDF on PARC's %s FK points: "
                      "%.9g" % (label, float(np.sum(np.maximum(0.0, -phi)))))
            # PARC's SDF alone, on points near the surface.
            pts = world_points(c64, c64["opt"]).reshape(1, -1, 3)
            phi = terrain_util.points_hf_sdf(pts, c64["terrain"].hf.unsqueeze(0),
                                             c64["terrain"].min_point.unsqueeze(0),
                                             c64["terrain"].dxdy, base_z=-10.0, inverted=True)
            near = pts[:, (phi.abs() < 1e-3)[0]]
            print("  PENETRATION at PARC's result, PARC's SDF on the %d world points (float64 FK) "
                  "within 1 mm of the surface:" % near.shape[1])
            # PARC tops its air columns at +10 m: their centres and half heights are ~5-11 m,
            # where float32 steps are 0.5-1 micrometre. Topped just above the terrain they
            # are smaller.
            hf = c64["terrain"].hf
            for top in (10.0, float(hf.max()) + 0.5):
                print("    air columns topped at %+5.2f m (terrain %.2f .. %.2f m): float32 %.9g, "
                      "float64 %.9g" % (top, float(hf.min()), float(hf.max()),
                                        parc_penetration(near.float(), c32["terrain"], -top),
                                        parc_penetration(near, c64["terrain"], -top)))


if __name__ == "__main__":
    main()

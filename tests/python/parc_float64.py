"""Float64 copies of PARC's objects, so that PARC's own code (imported, never copied) can be run
in float64 on the same inputs as its float32 run. Used by test_parc_live.py and
experiments/scripts/parc_float32_terms.py. Imports torch lazily and needs no shared folder."""
import copy


def doubled(obj):
    """A deep copy of obj with every floating-point tensor attribute in float64."""
    import torch
    out = copy.deepcopy(obj)
    for k, v in vars(out).items():
        if isinstance(v, torch.Tensor) and v.is_floating_point():
            setattr(out, k, v.double())
    return out


def char_model_in_float64(cm):
    """PARC's KinCharModel with its own tensors and its geoms' tensors in float64."""
    import torch
    out = doubled(cm)
    for b in range(out.get_num_bodies()):
        for g in out.get_geoms(b):
            for k, v in vars(g).items():
                if isinstance(v, torch.Tensor) and v.is_floating_point():
                    setattr(g, k, v.double())
    return out


def frames_in_float64(motion_util, m):
    """PARC's MotionFrames (motion_util is PARC's module) with every field in float64."""
    return motion_util.MotionFrames(root_pos=m.root_pos.double(), root_rot=m.root_rot.double(),
                                    joint_rot=m.joint_rot.double(), contacts=m.contacts.double())


def constraints_in_float64(body_constraints):
    """PARC's per-body lists of BodyConstraint with their points in float64."""
    return [[doubled(bc) for bc in body] for body in body_constraints]

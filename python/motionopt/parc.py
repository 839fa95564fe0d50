"""PARC's motion_optimization module, run by motionopt's C++ core.

    import motionopt.parc as motion_optimization

and a PARC script calls the same functions with the same arguments: PARC's MotionFrames
(torch tensors), SubTerrain, KinCharModel and lists of BodyConstraint go in, and PARC's types
come out (a MotionFrames of the input's class, loss tensors that backpropagate, body
constraints whose constraint_point is a tensor). Without torch, numpy arrays and any objects
with the same attributes work the same way.

This module only converts types: every number comes from the C++ functions of the same names
(optim/motion_optimization.h, optim/approx_body_constraints.h), through motionopt's numpy API.
Where we differ from PARC:
- src_body_vels / src_body_rot_vels are accepted and not read: the C++ loss derives them
  from the source motion (they are functions of it).
- the localized loss is the exact loss (PARC's localization only speeds up its brute-force SDF).
- a KinCharModel is read through its attributes into an MJCF model (mesh geoms are left out:
  body points come from the caller, and only sphere and box geoms enter a loss).
- optimization prints nothing unless progress=True (PARC prints every 25 iterations); log_file
  gets JSON lines; use_wandb is accepted and ignored.
"""
import enum
import hashlib
import os
import warnings
import weakref

import numpy as np

from . import _motionopt as _mo

try:
    import torch
except ImportError:  # numpy-only use
    torch = None


class LossType(enum.Enum):
    ROOT_POS_LOSS = 0
    ROOT_ROT_LOSS = 1
    JOINT_ROT_LOSS = 2
    SMOOTHNESS_LOSS = 3
    PENETRATION_LOSS = 4
    CONTACT_LOSS = 5
    SLIDING_LOSS = 6
    BODY_CONSTRAINT_LOSS = 7
    JERK_LOSS = 8
    LOOPING_LOSS = 9


class BodyConstraint:
    """Body stays at constraint_point (world, 3 values) over frames start..end (inclusive)."""

    start_frame_idx = 0
    end_frame_idx = 0
    constraint_point = None

    def __repr__(self):
        return "BodyConstraint(start_frame_idx=%d, end_frame_idx=%d, constraint_point=%r)" % (
            self.start_frame_idx, self.end_frame_idx, self.constraint_point)


class MotionFrames:
    """Stand-in for PARC's MotionFrames when the input is not one (numpy arrays)."""

    def __init__(self, root_pos=None, root_rot=None, joint_rot=None, body_pos=None,
                 body_rot=None, contacts=None):
        self.root_pos = root_pos
        self.root_rot = root_rot
        self.joint_rot = joint_rot
        self.body_pos = body_pos
        self.body_rot = body_rot
        self.contacts = contacts


# --- conversions -------------------------------------------------------------------------

def _is_tensor(x):
    return torch is not None and isinstance(x, torch.Tensor)


def _np(x, name):
    """A numpy view of a tensor or array (no copy for CPU tensors)."""
    if x is None:
        raise TypeError("%s: expected an array or tensor, got None" % name)
    if _is_tensor(x):
        return x.detach().cpu().numpy()
    return np.asarray(x)


def _like(array, like):
    """`array` (numpy) as the type of `like`: a tensor of its dtype and device, or numpy."""
    if _is_tensor(like):
        return torch.from_numpy(np.ascontiguousarray(array)).to(dtype=like.dtype, device=like.device)
    dtype = like.dtype if isinstance(like, np.ndarray) and like.dtype.kind == "f" else np.float32
    return np.asarray(array, dtype=dtype)


def _clone(x):
    if x is None:
        return None
    return x.clone() if _is_tensor(x) else np.array(x, copy=True)


def _num(v):
    return repr(float(v))


def _nums(values):
    return " ".join(_num(v) for v in np.asarray(_np(values, "value"), dtype=np.float64).reshape(-1))


def _kin_char_mjcf(cm):
    """MJCF text of a PARC KinCharModel, from the attributes its loader filled in."""
    names = list(cm._body_names)
    parents = [int(p) for p in _np(cm._parent_indices, "_parent_indices").reshape(-1)]
    trans = _np(cm._local_translation, "_local_translation")
    rots = _np(cm._local_rotation, "_local_rotation")
    children = {i: [] for i in range(len(names))}
    for i, p in enumerate(parents):
        if p >= 0:
            children[p].append(i)

    def joint_xml(b):
        j = cm._joints[b]
        kind = j.joint_type.name
        if kind == "ROOT":
            return ['<freejoint name="root"/>']
        limits = None if j.limits is None else np.asarray(_np(j.limits, "limits"), dtype=np.float64)
        if kind == "HINGE":
            rng = "" if limits is None else ' range="%s"' % _nums(limits.reshape(-1)[:2])
            return ['<joint name="%s" type="hinge" axis="%s"%s/>' % (j.name, _nums(j.axis), rng)]
        if kind == "SPHERICAL":
            out = []
            for k, axis in enumerate(("1 0 0", "0 1 0", "0 0 1")):
                rng = "" if limits is None else ' range="%s"' % _nums(limits[k])
                out.append('<joint name="%s_%s" type="hinge" axis="%s"%s/>' % (j.name, "xyz"[k], axis, rng))
            return out
        return []  # FIXED

    def geom_xml(b):
        out = []
        for g in (cm._geoms[b] if cm._geoms is not None else []):
            kind = g._shape_type.name
            quat = "" if g._quat is None else ' quat="%s"' % _nums(np.roll(np.asarray(g._quat, dtype=np.float64), 1))
            offset, dims = _np(g._offset, "_offset"), _np(g._dims, "_dims")
            if kind in ("SPHERE", "BOX", "CYLINDER"):
                out.append('<geom type="%s" pos="%s" size="%s"%s/>' % (kind.lower(), _nums(offset), _nums(dims), quat))
            elif kind == "CAPSULE":
                end = np.asarray(offset, dtype=np.float64) + np.asarray(dims, dtype=np.float64)
                out.append('<geom type="capsule" fromto="%s %s" size="%s"/>' % (_nums(offset), _nums(end), _num(g._radius)))
        return out

    def body_xml(b, depth):
        pad = "  " * depth
        quat = np.roll(np.asarray(rots[b], dtype=np.float64), 1)  # (x, y, z, w) -> MJCF (w, x, y, z)
        lines = ['%s<body name="%s" pos="%s" quat="%s">' % (pad, names[b], _nums(trans[b]), _nums(quat))]
        lines += [pad + "  " + x for x in joint_xml(b) + geom_xml(b)]
        for c in children[b]:
            lines += body_xml(c, depth + 1)
        lines.append(pad + "</body>")
        return lines

    lines = ['<mujoco model="kin_char_model">', '<compiler angle="radian"/>', "<worldbody>"]
    lines += body_xml(0, 1)
    lines.append("</worldbody>")
    contact_names = getattr(cm, "_contact_body_names", None)
    if contact_names is not None:
        lines.append('<custom><text name="contact_bodies" data="%s"/></custom>' % " ".join(contact_names))
    lines.append("</mujoco>")
    return "\n".join(lines)


_characters = weakref.WeakKeyDictionary()


def _character(char_model):
    """motionopt.Character for a KinCharModel (cached while its attributes stay the same)."""
    if isinstance(char_model, _mo.Character):
        return char_model
    if isinstance(char_model, (str, os.PathLike)):
        return _mo.Character(os.fspath(char_model))
    if not hasattr(char_model, "_body_names"):
        raise TypeError("char_model: expected a PARC KinCharModel, a motionopt.Character or an "
                        "MJCF path, got %s" % type(char_model).__name__)
    xml = _kin_char_mjcf(char_model)
    cached = _characters.get(char_model)
    if cached is not None and cached[0] == xml:
        return cached[1]
    character = _mo.Character.from_mjcf_string(xml, "KinCharModel")
    _characters[char_model] = (xml, character)
    return character


_terrains = weakref.WeakKeyDictionary()


def _terrain(terrain):
    """motionopt.Terrain (exact heightfield backend) for a SubTerrain (cached while unchanged)."""
    if isinstance(terrain, _mo.Terrain):
        return terrain
    if not (hasattr(terrain, "hf") and hasattr(terrain, "min_point") and hasattr(terrain, "dxdy")):
        raise TypeError("terrain: expected a PARC SubTerrain (hf, min_point, dxdy) or a "
                        "motionopt.Terrain, got %s" % type(terrain).__name__)
    hf = _np(terrain.hf, "terrain.hf")
    min_point = _np(terrain.min_point, "terrain.min_point")
    dxdy = np.asarray(_np(terrain.dxdy, "terrain.dxdy"), dtype=np.float64).reshape(-1)
    if dxdy.size != 2 or dxdy[0] != dxdy[1]:
        raise ValueError("terrain.dxdy: square cells expected (dx == dy), got %s" % dxdy)
    key = hashlib.sha1(np.ascontiguousarray(hf).tobytes() + np.asarray(min_point).tobytes() +
                       dxdy.tobytes()).digest()
    try:
        cached = _terrains.get(terrain)
    except TypeError:  # not weakly referenceable
        cached = None
    if cached is not None and cached[0] == key:
        return cached[1]
    result = _mo.Terrain.heightfield(hf, min_point, float(dxdy[0]), backend="heightfield")
    try:
        _terrains[terrain] = (key, result)
    except TypeError:
        pass
    return result


def _motion(root_pos, root_rot, joint_rot, contacts, prefix=""):
    return _mo.Motion(_np(root_pos, prefix + "root_pos"), _np(root_rot, prefix + "root_rot"),
                      _np(joint_rot, prefix + "joint_rot"),
                      None if contacts is None else _np(contacts, "contacts"))


def _body_points(body_points):
    if body_points is None or isinstance(body_points, (str, bytes)):
        raise TypeError("body_points: expected a list with one (N, 3) tensor or array per body")
    return [_np(p, "body_points[%d]" % i) for i, p in enumerate(body_points)]


def _constraints(body_constraints):
    """Our BodyConstraint objects for PARC's lists (None: no constraints)."""
    if body_constraints is None:
        return []
    out = []
    for b, body in enumerate(body_constraints):
        lst = []
        for c in body:
            point = np.asarray(_np(c.constraint_point, "body_constraints[%d] point" % b), dtype=np.float64)
            lst.append(_mo.BodyConstraint(int(c.start_frame_idx), int(c.end_frame_idx), point.reshape(-1)))
        out.append(lst)
    return out


def _weights(**weights):
    return {k: float(v) for k, v in weights.items()}


def _parc_losses(losses):
    """Our term names -> PARC's LossType keys (JERK_SIMPLE_LOSS is PARC's simplified JERK);
    terms PARC does not have (JOINT_LIMIT_LOSS, off at PARC's weights) are left out."""
    out = {}
    for name, value in losses.items():
        key = "JERK_LOSS" if name == "JERK_SIMPLE_LOSS" else name
        if key in LossType.__members__:
            out[LossType[key]] = value
    return out


if torch is not None:
    class _MotionLoss(torch.autograd.Function):
        """TOTAL as a tensor; backward multiplies the C++ gradient."""

        @staticmethod
        def forward(ctx, root_pos, root_rot, joint_dof, total, g_pos, g_rot, g_dof):
            ctx.save_for_backward(g_pos, g_rot, g_dof)
            return total.clone()

        @staticmethod
        def backward(ctx, grad_output):
            g_pos, g_rot, g_dof = ctx.saved_tensors
            return grad_output * g_pos, grad_output * g_rot, grad_output * g_dof, None, None, None, None


def _loss(tgt, source, character, **kwargs):
    """(loss, PARC losses dict): a differentiable tensor when tgt holds tensors needing grad."""
    tgt_np = tuple(_np(x, n) for x, n in zip(tgt, ("tgt_root_pos", "tgt_root_rot", "tgt_joint_dof")))
    needs_grad = any(_is_tensor(x) and x.requires_grad for x in tgt)
    if needs_grad:
        losses, grad = _mo.evaluate(character, tgt_np, source=source, gradient=True, **kwargs)
    else:
        losses = _mo.evaluate(character, tgt_np, source=source, **kwargs)
    total = losses["TOTAL"]
    like = tgt[0]
    if _is_tensor(like):
        total_t = torch.tensor(total, dtype=like.dtype, device=like.device)
        if needs_grad:
            g = [_like(grad[k], x) for k, x in zip(("root_pos", "root_rot_expmap", "joint_dof"), tgt)]
            total_t = _MotionLoss.apply(tgt[0], tgt[1], tgt[2], total_t, *g)
        return total_t, _parc_losses(losses)
    return total, _parc_losses(losses)


def _frames_like(src, result_motion, character):
    """PARC's MotionFrames (of the input's own class when it has one) for a motionopt.Motion."""
    try:
        out = type(src)(root_pos=_like(result_motion.root_pos, src.root_pos),
                  root_rot=_like(result_motion.root_rot, src.root_rot),
                  joint_rot=_like(result_motion.joint_rot, src.joint_rot),
                  contacts=_clone(src.contacts))
    except TypeError:
        out = MotionFrames(root_pos=_like(result_motion.root_pos, src.root_pos),
                           root_rot=_like(result_motion.root_rot, src.root_rot),
                           joint_rot=_like(result_motion.joint_rot, src.joint_rot),
                           contacts=_clone(src.contacts))
    return out


def _source_motion(src_motion_frames):
    for field in ("root_pos", "root_rot", "joint_rot"):
        if getattr(src_motion_frames, field, None) is None:
            raise TypeError("src_motion_frames: expected a MotionFrames with %s, root_rot, "
                            "joint_rot and contacts" % field)
    return _motion(src_motion_frames.root_pos, src_motion_frames.root_rot,
                   src_motion_frames.joint_rot, getattr(src_motion_frames, "contacts", None))


def _check_result(result):
    if result.error:
        warnings.warn("motionopt: " + result.error + "; returning the last finite iterate",
                      RuntimeWarning, stacklevel=3)


# --- PARC's functions ----------------------------------------------------------------------

def compute_approx_body_constraints(root_pos, root_rot, joint_rot, contacts, char_model, terrain,
                                    projection="parc"):
    """PARC's constraints from the contact labels; projection 'parc' is PARC's SGD onto the
    heightfield columns, 'closest' the exact closest surface point."""
    character = _character(char_model)
    motion = _motion(root_pos, root_rot, joint_rot, contacts)
    found = _mo.constraints(character, motion, _terrain(terrain), projection=projection)
    out = []
    for body in found:
        lst = []
        for c in body:
            bc = BodyConstraint()
            bc.start_frame_idx = int(c.start_frame)
            bc.end_frame_idx = int(c.end_frame)
            bc.constraint_point = _like(c.point, root_pos)
            lst.append(bc)
        out.append(lst)
    return out


def motion_terrain_contact_loss(tgt_root_pos, tgt_root_rot, tgt_joint_dof,
                                src_root_pos, src_root_rot_quat, src_joint_rot, src_body_vels,
                                src_body_rot_vels, contacts, terrain, body_points, char_model,
                                w_root_pos, w_root_rot, w_joint_rot, w_smoothness, w_penetration,
                                w_contact, w_sliding, w_body_constraints, w_jerk,
                                body_constraints, max_jerk):
    """(weighted total, {LossType: unweighted term}); the total backpropagates into the
    tgt_* tensors that require grad."""
    character = _character(char_model)
    source = _motion(src_root_pos, src_root_rot_quat, src_joint_rot, contacts, "src_")
    return _loss((tgt_root_pos, tgt_root_rot, tgt_joint_dof), source, character,
                 terrain=_terrain(terrain), body_points=_body_points(body_points),
                 body_constraints=_constraints(body_constraints),
                 **_weights(w_root_pos=w_root_pos, w_root_rot=w_root_rot, w_joint_rot=w_joint_rot,
                            w_smoothness=w_smoothness, w_penetration=w_penetration,
                            w_contact=w_contact, w_sliding=w_sliding,
                            w_body_constraints=w_body_constraints, w_jerk=w_jerk,
                            max_jerk=max_jerk))


def motion_terrain_contact_loss_localized(tgt_root_pos, tgt_root_rot, tgt_joint_dof,
                                          src_root_pos, src_root_rot_quat, src_joint_rot,
                                          src_body_vels, src_body_rot_vels, contacts, terrain,
                                          body_points, char_model, w_root_pos, w_root_rot,
                                          w_joint_rot, w_smoothness, w_penetration, w_contact,
                                          w_sliding, w_body_constraints, w_jerk,
                                          body_constraints, max_jerk):
    """PARC localizes its SDF for speed only; with an exact SDF this is the same loss."""
    return motion_terrain_contact_loss(
        tgt_root_pos, tgt_root_rot, tgt_joint_dof, src_root_pos, src_root_rot_quat, src_joint_rot,
        src_body_vels, src_body_rot_vels, contacts, terrain, body_points, char_model,
        w_root_pos, w_root_rot, w_joint_rot, w_smoothness, w_penetration, w_contact, w_sliding,
        w_body_constraints, w_jerk, body_constraints, max_jerk)


def simplified_motion_loss(tgt_root_pos, tgt_root_rot, tgt_joint_dof, src_root_pos,
                           src_root_rot_quat, src_joint_rot, char_model, w_root_pos, w_root_rot,
                           w_joint_rot, w_jerk):
    """Terms 1-3 and the squared jerk (PARC's JERK_LOSS key)."""
    character = _character(char_model)
    source = _motion(src_root_pos, src_root_rot_quat, src_joint_rot, None, "src_")
    return _loss((tgt_root_pos, tgt_root_rot, tgt_joint_dof), source, character,
                 simplified=True,
                 **_weights(w_root_pos=w_root_pos, w_root_rot=w_root_rot,
                            w_joint_rot=w_joint_rot, w_jerk=w_jerk))


def motion_contact_optimization(src_motion_frames, body_points, terrain, char_model, num_iters,
                                step_size, w_root_pos, w_root_rot, w_joint_rot, w_smoothness,
                                w_penetration, w_contact, w_sliding, w_body_constraints, w_jerk,
                                body_constraints, max_jerk, exp_name, use_wandb, log_file,
                                progress=False, callback=None):
    """Adam on PARC's losses; returns a MotionFrames with the source's contacts."""
    character = _character(char_model)
    result = _mo.optimize(
        character, _source_motion(src_motion_frames), _terrain(terrain),
        body_points=_body_points(body_points), body_constraints=_constraints(body_constraints),
        callback=callback, progress=progress, num_iters=int(num_iters), step_size=float(step_size),
        exp_name=exp_name or None, use_wandb=bool(use_wandb),
        log_file=None if log_file is None else os.fspath(log_file),
        **_weights(w_root_pos=w_root_pos, w_root_rot=w_root_rot, w_joint_rot=w_joint_rot,
                   w_smoothness=w_smoothness, w_penetration=w_penetration, w_contact=w_contact,
                   w_sliding=w_sliding, w_body_constraints=w_body_constraints, w_jerk=w_jerk,
                   max_jerk=max_jerk))
    _check_result(result)
    return _frames_like(src_motion_frames, result.motion, character)


def simplified_motion_optimization(src_motion_frames, char_model, num_iters, step_size,
                                   w_root_pos, w_root_rot, w_joint_rot, w_jerk, exp_name="",
                                   use_wandb=False, log_file=None, progress=False, callback=None):
    """Adam on terms 1-3 and the squared jerk."""
    character = _character(char_model)
    result = _mo.optimize(
        character, _source_motion(src_motion_frames), simplified=True, callback=callback,
        progress=progress, num_iters=int(num_iters), step_size=float(step_size),
        exp_name=exp_name or None, use_wandb=bool(use_wandb),
        log_file=None if log_file is None else os.fspath(log_file),
        **_weights(w_root_pos=w_root_pos, w_root_rot=w_root_rot, w_joint_rot=w_joint_rot,
                   w_jerk=w_jerk))
    _check_result(result)
    return _frames_like(src_motion_frames, result.motion, character)


__all__ = [
    "LossType", "BodyConstraint", "MotionFrames", "compute_approx_body_constraints",
    "motion_terrain_contact_loss", "motion_terrain_contact_loss_localized",
    "simplified_motion_loss", "motion_contact_optimization", "simplified_motion_optimization",
]

"""motionopt from Python: PARC's motion optimizer in C++ on numpy arrays.

    import motionopt
    char = motionopt.Character("humanoid.xml")
    clip = motionopt.read_motion("clip.pkl", char)       # a MotionFile (motion, terrain_data, ...)
    result = motionopt.optimize(char, clip, num_iters=200, w_contact=100.0)
    motionopt.write_motion("clip_opt.pkl", result.motion_file, char)

Keyword arguments of body_points, evaluate, optimize and constraints are the config file's
keys (see README); a nested key is a dict (char_point_samples={"box_dim_x": 3}, terrain=
{"backend": "vdb"}). Every call runs in C++ with the GIL released. `motionopt.parc` has
PARC's motion_optimization functions under PARC's names and signatures.
"""
from ._motionopt import (  # noqa: F401
    BodyConstraint,
    Character,
    Motion,
    MotionFile,
    OptimizeResult,
    Terrain,
    body_points,
    constraints,
    evaluate,
    fk,
    motion_from_params,
    optimize,
    params,
    read_motion,
    write_motion,
)

__all__ = [
    "BodyConstraint", "Character", "Motion", "MotionFile", "OptimizeResult", "Terrain",
    "body_points", "constraints", "evaluate", "fk", "motion_from_params", "optimize", "params",
    "read_motion", "write_motion",
]

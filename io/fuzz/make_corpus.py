#!/usr/bin/python3
"""Writes the small seed corpus for the pickle fuzzer (io/fuzz/corpus/). Synthetic values
only: a few of each opcode family, numpy arrays in the layouts numpy writes, an ms-like file
with nested pickles and a MimicKit-like file. Run with Debian's python3 (needs numpy)."""
import json
import os
import pickle
import sys

import numpy as np

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'corpus')
os.makedirs(out, exist_ok=True)


class BodyConstraint:
    pass


def save(name, obj, protocol):
    with open(os.path.join(out, name), 'wb') as f:
        pickle.dump(obj, f, protocol=protocol)


shared = [1, 2]
scalars = {'i': [0, 255, 65536, -1, 2**40, -2**63], 'f': [0.5, -1e300], 'b': [True, False, None],
           's': 'h\u00e9', 'y': b'\x00\xff', 't': ((), (1,), (1, 2), (1, 2, 3, 4)), 'm': [shared, shared]}
for p in (2, 3, 4, 5):
    save('scalars_p%d.pkl' % p, scalars, p)

arrays = {'f4': np.arange(6, dtype=np.float32).reshape(2, 3), 'f8F': np.asfortranarray(np.ones((2, 2))),
          'i1': np.array([-1, 1], dtype=np.int8), 'i8': np.array([3], dtype=np.int64),
          'u1': np.array([7], dtype=np.uint8), 'b1': np.array([True]), 'e': np.zeros((0, 3), np.float32),
          'sc': np.float32(1.5), 'z': np.array(2.0)}
for p in (2, 4, 5):
    save('arrays_p%d.pkl' % p, arrays, p)

bc = BodyConstraint()
bc.start_frame_idx, bc.end_frame_idx, bc.constraint_point = 0, 1, np.zeros(3, np.float32)
save('object_p4.pkl', [bc, {'start_frame_idx': 1, 'end_frame_idx': 1, 'constraint_point': np.ones(3, np.float32)}], 4)

T, B = 2, 3
motion = {'root_pos': np.zeros((T, 3), np.float32), 'root_rot': np.tile(np.float32([0, 0, 0, 1]), (T, 1)),
          'joint_rot': np.tile(np.float32([0, 0, 0, 1]), (T, B - 1, 1)), 'body_contacts': np.zeros((T, B), np.float32),
          'fps': 30, 'loop_mode': 'CLAMP'}
terrain = {'hf': np.zeros((2, 2), np.float32), 'hf_maxmin': np.zeros((2, 2, 2), np.float32),
           'min_point': np.zeros(2, np.float32), 'dx': 0.4}
misc = {'opt:body_constraints': [[], [], []], 'path_nodes': np.zeros((2, 3), np.float32)}
save('ms_like_p4.pkl', {'motion_data': pickle.dumps(motion, protocol=4),
                        'terrain_data': pickle.dumps(terrain, protocol=4),
                        'misc_data': pickle.dumps(misc, protocol=4)}, 4)
# The motion fuzzer's character has 3 bodies: root, a hinge, a ball joint (4 dofs).
save('mimickit_like_p4.pkl', {'loop_mode': 1, 'fps': 30, 'frames': [[0.0] * 10, [0.1] * 10]}, 4)
save('mimickit_array_p4.pkl', {'loop_mode': 0, 'fps': 30.0, 'frames': np.zeros((2, 10), np.float32)}, 4)


def lists(d):
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in d.items()}


misc_json = {'opt:body_constraints': [[], [{'start_frame_idx': 0, 'end_frame_idx': 1,
                                            'constraint_point': [0.0, 0.0, 1.0]}], []]}
with open(os.path.join(out, 'ms_like.json'), 'w') as f:
    json.dump({'misc_data': misc_json, 'motion_data': lists(motion), 'terrain_data': lists(terrain)}, f)
print('wrote', len(os.listdir(out)), 'files to', out, file=sys.stderr)

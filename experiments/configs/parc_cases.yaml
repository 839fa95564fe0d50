# The weights of ../shared/parc/cases/*/weights.yaml (PARC's own runs of those cases) with
# PARC's default point sampling. Give --char, --motion and --out on the command line.
num_iters: 100
step_size: 0.001
w_root_pos: 1
w_root_rot: 10
w_joint_rot: 1
w_smoothness: 10
w_penetration: 100
w_contact: 100
w_sliding: 1000
w_body_constraints: 500
w_jerk: 1
max_jerk: 1000
frame_stride: 1
auto_compute_body_constraints: false
char_point_samples:
  sphere_num_subdivisions: 0
  box_num_slices: 2
  box_dim_x: 3
  box_dim_y: 6
  capsule_num_circle_points: 4
  capsule_num_sphere_subdivisions: 0
  capsule_num_cylinder_slices: 4
  parc_capsule_orientation: true  # PARC's ring angle for oblique capsules (its points exactly)
terrain:
  backend: auto
threads: 0

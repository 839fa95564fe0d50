# owned by the kinematics module; see README

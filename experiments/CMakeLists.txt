# owned by the experiments module; see README

# owned by the geometry module; see README

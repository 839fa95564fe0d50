# owned by the optim module; see README

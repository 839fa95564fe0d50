# owned by the io module; see README

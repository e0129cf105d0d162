bounds: [0, 0, 20

robot:
	radius: 1

format: mrrt-scenario/1
bounds: [0, 0, 20, 12]
start: !!binary aGVsbG8=
goal: [18, 6]

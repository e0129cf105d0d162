format: mrrt-scenario/1
b: &b [0, 0, 20, 12]
bounds: *b
start: [2, 5]
goal: [18, 6]

format: mrrt-scenario/1
bounds: [0, 0, !!float 20, 12]
start: [2, 5]
goal: [18, 6]

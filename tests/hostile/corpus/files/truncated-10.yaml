format: mrrt-scenario/1
name: hostile b
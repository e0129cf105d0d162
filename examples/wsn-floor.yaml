# A sensor-network mission on a floor plan given as polygons (examples/maps/polygons/
# floor.geojson: rooms off a corridor with 1 m doors): static nodes in the rooms and the
# corridor, the four in the two top-right rooms failed, three mobile nodes from the bottom-left
# room that repair the coverage through the doors. `mrrt wsn examples/wsn-floor.yaml`
format: mrrt-scenario/1
name: floor
bounds: [0, 0, 30, 20]
robot: {radius: 0.2, speed: 1.0}
polygons: {file: maps/polygons/floor.geojson}   # relative to this file's folder
static_nodes:
  radius: 0.1
  sensing_radius: 4.0
  positions:
    - [4, 12.5]
    - [4, 18.5]
    - [12, 13]
    - [12, 18]
    - [19.5, 13]
    - [19.5, 18]
    - [26.5, 13]
    - [26.5, 18]
    - [2, 10]
    - [9, 10]
    - [20, 10]
    - [27, 10]
    - [5, 6]
    - [12, 3]
    - [18, 7]
    - [24, 5]
mobile_nodes:
  radius: 0.2
  positions: [[2, 3], [4, 2], [6, 3]]
failures: {nodes: [4, 5, 6, 7]}

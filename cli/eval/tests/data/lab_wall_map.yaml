# The paper's lab: eight tag36h11 markers (ids 1..8, 0.20 m black square) on one wall.
# World frame (REP-103): z up; the wall is the plane y = 6.0 and the markers face into the room
# (-y). Marker frame: x right and y up as seen from the front, z out of the face, so
# rpy_deg [90, 0, 0] maps marker x -> world +x, marker y -> world +z, marker z -> world -y.
# Centres 0.724 m above the floor (the prototype's map). The prototype laid the corners out in
# x and y; on a wall they differ in x and z, as here.
family: tag36h11
markers:
  - {id: 1, size: 0.20, position: [0.800, 6.0, 0.724], rpy_deg: [90, 0, 0]}
  - {id: 2, size: 0.20, position: [1.440, 6.0, 0.724], rpy_deg: [90, 0, 0]}
  - {id: 3, size: 0.20, position: [2.045, 6.0, 0.724], rpy_deg: [90, 0, 0]}
  - {id: 4, size: 0.20, position: [2.579, 6.0, 0.724], rpy_deg: [90, 0, 0]}
  - {id: 5, size: 0.20, position: [3.175, 6.0, 0.724], rpy_deg: [90, 0, 0]}
  - {id: 6, size: 0.20, position: [3.747, 6.0, 0.724], rpy_deg: [90, 0, 0]}
  - {id: 7, size: 0.20, position: [4.343, 6.0, 0.724], rpy_deg: [90, 0, 0]}
  - {id: 8, size: 0.20, position: [4.877, 6.0, 0.724], rpy_deg: [90, 0, 0]}

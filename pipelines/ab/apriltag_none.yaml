# Table 1 protocol: the classic path without a filter (raw EPnP poses). Identical to
# apriltag_butterworth.yaml except the filter, so yolotag-ab pairs the two for the filter plots.
name: apriltag_none
camera:
  calibration: ../config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: ../config/lab_wall_map.yaml
source:
  plugin: sim
  trajectory: spiral_eight
  preset: paper
  duration_s: 0      # one lap
  seed: 0
  color: false       # the apriltag detector reads grey: the sim renders only the luma plane
detector:
  plugin: apriltag
  family: tag36h11
  threads: 2         # as the yolov8 rows: both detectors get the two cores
solver:
  plugin: epnp
filter:
  plugin: none
sinks:
  - {plugin: csv, path: ../../out/ab/apriltag_none/poses.csv}

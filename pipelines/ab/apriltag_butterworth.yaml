# Table 1 protocol (docs/evaluation.md, pipelines/ab/README.md): the classic path — libapriltag
# corners, one EPnP solve over all markers, the paper's 2nd-order Butterworth low-pass — on the
# simulated lab. The trajectory and the seed are set by run_table1.sh (source.trajectory,
# source.seed); the output paths by yolotag-ab.
name: apriltag_butterworth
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
  plugin: butterworth
  order: 2
  cutoff_hz: 5.0     # the paper's notebook: analog prototype at 2*pi*5 rad/s, bilinear transform
  mode: causal       # real time: the delay the paper names as the filter's drawback
sinks:
  - {plugin: csv, path: ../../out/ab/apriltag_butterworth/poses.csv}

# Table 1 protocol with the `kalman` filter (plugins/filters/kalman, docs/filters.md): identical
# to apriltag_none.yaml except the filter. Noise parameters fitted by kalman_tune (maximum
# likelihood of the innovations, unclipped) on seed 0 of both eights jointly, before any run of
# seeds 1-3:
#   build/bin/kalman_tune out/tune/spiral_eight.rec.csv out/tune/rect_eight.rec.csv
# (records written by this pipeline with --set source.seed=0 --set filter.record_path=...).
# The sim flies both eights at a constant 0.95 m, and the fit found it: process_z is ~0, i.e.
# the filter believes the altitude does not change. apriltag_kalman_zfree.yaml gives z the
# same process noise as x and y, for a drone that does change altitude.
# This file: the same with process_z = process_xy (altitude free to change).
name: apriltag_kalman_zfree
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
  plugin: kalman
  mode: causal
  model: constant_velocity
  process_xy: 0.1405
  process_z: 0.1405
  process_yaw_deg: 102.3
  use_pose_covariance: true
  covariance_scale: 0.3294
  gate_chi2: 18.47
  max_gap_s: 0.5
sinks:
  - {plugin: csv, path: ../../out/ab/apriltag_kalman_zfree/poses.csv}

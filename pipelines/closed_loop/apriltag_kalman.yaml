# Table 1, closed loop (docs/control.md, pipelines/closed_loop/README.md): the apriltag + kalman path
# steering the simulated Bebop2 (the sim source's flight model, dynamics: closed_loop) along
# the reference through the `controller` sink. The trajectory is the controller's
# (sinks.0.trajectory); run_table1_closed_loop.sh sets it, the seed and the preset.
name: closed_loop_apriltag_kalman
camera:
  calibration: ../config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: ../config/lab_wall_map.yaml
source:
  plugin: sim
  trajectory: spiral_eight
  preset: paper
  dynamics: closed_loop   # the flight model, flown by the controller below
  seed: 0
  color: false       # the apriltag detector reads grey: the sim renders only the luma plane
detector:
  plugin: apriltag
  family: tag36h11
  threads: 2         # as the yolov8 rows: both detectors get the two cores
solver:
  plugin: epnp
filter:
  # Fitted by pipelines/closed_loop/tune_kalman.sh on closed-loop flights of seed 0 (both eights,
  # take-off to landing); the open-loop fit of pipelines/ab/ (process_z 1.2e-5: the eights hold
  # their altitude) cannot follow a take-off and makes the altitude loop oscillate (docs/filters.md).
  plugin: kalman
  mode: causal
  model: constant_velocity
  process_xy: 0.0725
  process_z: 0.1204
  process_yaw_deg: 100.7
  use_pose_covariance: true
  covariance_scale: 0.3009
  max_gap_s: 0.5
sinks:
  # The controller comes first: the csv sink then writes the reference of the same frame.
  - plugin: controller
    output: sim
    arm: true
    trajectory: spiral_eight
    latency_ms: 200    # the sim's 6 frames of latency at 30 fps (this filter adds none to speak of)
    log_path: ../../out/closed_loop/apriltag_kalman/controller.csv
  - {plugin: csv, path: ../../out/closed_loop/apriltag_kalman/poses.csv}

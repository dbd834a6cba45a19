# The classic path with the `kalman` filter instead of the Butterworth, on the simulated Bebop2
# flying the spiral eight. The noise parameters are the Table 1 fit (pipelines/ab/apriltag_kalman.yaml,
# kalman_tune on seed 0); docs/filters.md compares the three filters.
#   yolotag-run pipelines/sim_apriltag_spiral_eight_kalman.yaml
#   yolotag-run pipelines/sim_apriltag_spiral_eight_kalman.yaml --set filter.mode=smoother   # offline
#   yolotag-run pipelines/sim_apriltag_spiral_eight_kalman.yaml --set filter.predict_ms=40   # for a controller
# process_z ~ 0 is what the fit found on the sim's constant-altitude flights; on a drone that
# changes altitude use the closed-loop fit (pipelines/closed_loop/apriltag_kalman.yaml, fitted on
# flights from take-off to landing). Ungated (the default): the pose covariance weighs the outliers.
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map.yaml
source:   {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 0, color: false}
detector: {plugin: apriltag, family: tag36h11, decimate: 2, threads: 2}
solver:   {plugin: epnp}
filter:
  plugin: kalman
  model: constant_velocity
  process_xy: 0.1405
  process_z: 1.22e-05
  process_yaw_deg: 102.3
  covariance_scale: 0.3294
sinks:
  - plugin: csv
    path: ../out/sim_apriltag_spiral_eight_kalman/poses.csv

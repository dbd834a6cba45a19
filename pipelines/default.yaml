# The default pipeline of the README's first command: the paper's method end to end with no data
# and no drone. The simulated Bebop2 flies the spiral eight in the paper's lab (paper preset:
# blur, noise, JPEG); libapriltag finds the markers; one EPnP solve over all markers' corners
# gives the pose; a 2nd-order Butterworth smooths it. Poses with ground truth go to
# out/default/poses.csv; score them with
#   build/bin/yolotag-eval out/default/poses.csv
name: default
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map.yaml
# The apriltag detector reads grey images: the sim renders only the luma plane (color: false).
source:   {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 0, color: false}
detector: {plugin: apriltag, family: tag36h11, decimate: 2, threads: 2}
solver:   {plugin: epnp}
filter:   {plugin: butterworth, order: 2, cutoff_hz: 4.0}
sinks:
  - plugin: csv
    path: ../out/default/poses.csv
    detections_path: ../out/default/detections.csv

# The classic path (the paper's method without the learned detector) on the simulated Bebop2
# flying the spiral eight (minimum-snap figure eight):
# libapriltag finds the markers; EPnP over all markers' corners, no filter (the raw solver output).
# Variants: sim_apriltag_spiral_eight.yaml (epnp + butterworth), sim_apriltag_spiral_eight_ippe.yaml,
# sim_apriltag_spiral_eight_none.yaml (no filter).
#   yolotag-run pipelines/sim_apriltag_spiral_eight_none.yaml
#   yolotag-run pipelines/sim_apriltag_spiral_eight_none.yaml --set source.seed=3 --set source.preset=hard
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map.yaml
# The apriltag detector reads grey images: the sim renders only the luma plane (color: false).
source:   {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 0, color: false}
detector: {plugin: apriltag, family: tag36h11, decimate: 2, threads: 2}
solver:   {plugin: epnp}
filter:   {plugin: none}
sinks:
  - plugin: csv
    path: ../out/sim_apriltag_spiral_eight_none/poses.csv
    detections_path: ../out/sim_apriltag_spiral_eight_none/detections.csv
    gt_markers_path: ../out/sim_apriltag_spiral_eight_none/gt_markers.csv

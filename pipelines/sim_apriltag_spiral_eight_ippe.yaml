# The classic path (the paper's method without the learned detector) on the simulated Bebop2
# flying the spiral eight (minimum-snap figure eight):
# libapriltag finds the markers; IPPE over all markers' corners (one wall: coplanar), then a
# 2nd-order Butterworth.
# Variants: sim_apriltag_spiral_eight.yaml (epnp + butterworth), sim_apriltag_spiral_eight_ippe.yaml,
# sim_apriltag_spiral_eight_none.yaml (no filter).
#   yolotag-run pipelines/sim_apriltag_spiral_eight_ippe.yaml
#   yolotag-run pipelines/sim_apriltag_spiral_eight_ippe.yaml --set source.seed=3 --set source.preset=hard
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map.yaml
# The apriltag detector reads grey images: the sim renders only the luma plane (color: false).
source:   {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 0, color: false}
detector: {plugin: apriltag, family: tag36h11, decimate: 2, threads: 2}
solver:   {plugin: ippe}
# Causal, as on the drone: 4 Hz keeps the lag (~2 cm at 0.4 m/s) inside the error budget
# (docs/results.md has the sweep). Offline, --set filter.mode=zero_phase --set
# filter.cutoff_hz=2 removes the lag: ATE about a third.
filter:   {plugin: butterworth, order: 2, cutoff_hz: 4.0}
sinks:
  - plugin: csv
    path: ../out/sim_apriltag_spiral_eight_ippe/poses.csv
    detections_path: ../out/sim_apriltag_spiral_eight_ippe/detections.csv
    gt_markers_path: ../out/sim_apriltag_spiral_eight_ippe/gt_markers.csv

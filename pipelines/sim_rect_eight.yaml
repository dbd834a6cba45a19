# A simulated Bebop2 flies the paper's rectangular eight (straight segments, sharp corners,
# constant speed; 3.6 m x 3.0 m at 0.95 m, facing the marker wall) past the eight tag36h11 markers of the lab; every frame
# carries the true body pose, which the csv sink writes beside the estimate.
#   yolotag-run pipelines/sim_rect_eight.yaml
#   yolotag-run pipelines/sim_rect_eight.yaml --set source.preset=hard --set source.seed=3
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map.yaml
source:
  plugin: sim
  trajectory: rect_eight
  preset: paper
  center: [2.84, 3.0]
  size: [3.6, 3.0]
  altitude: 0.95
  speed: 0.4
  duration_s: 0      # one lap
  seed: 0
sinks:
  - {plugin: csv, path: ../out/sim_rect_eight/poses.csv, gt_markers_path: ../out/sim_rect_eight/gt_markers.csv}

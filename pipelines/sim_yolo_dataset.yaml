# YOLO training data from the simulated lab: ten minutes of spiral-eight flight at the paper
# preset, every 3rd frame, as an ultralytics pose dataset (class per marker id, box, the four
# corners as keypoints) with train/val/test splits. Vary seed, texture_seed, preset and
# trajectory (and the sink's prefix) to grow and diversify the set:
#   yolotag-run pipelines/sim_yolo_dataset.yaml --set source.seed=1 --set sinks.0.prefix=s1_
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map.yaml
source:
  plugin: sim
  trajectory: spiral_eight
  preset: paper
  duration_s: 600
  seed: 0
sinks:
  - plugin: yolo_dataset
    path: ../out/yolo_dataset
    class_ids: [1, 2, 3, 4, 5, 6, 7, 8]
    every_n: 3
    split: [0.8, 0.1, 0.1]
    prefix: s0_

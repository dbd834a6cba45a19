# Table 1 protocol: the YoloTag path without a filter — the shipped YOLOv8 model (each found
# marker's code read at full resolution in its region, the network's id and corner keypoints
# where it does not decode), EPnP over all markers, raw poses. Identical to
# yolov8_butterworth.yaml except the filter, so yolotag-ab pairs the two for the filter plots.
name: yolov8_none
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
detector:
  plugin: yolov8
  model: ../../plugins/detectors/yolov8/models/yolotag_n.onnx
  threads: 2
solver:
  plugin: epnp
filter:
  plugin: none
sinks:
  - {plugin: csv, path: ../../out/ab/yolov8_none/poses.csv}

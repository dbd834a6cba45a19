# Auto-labelling of real footage, the paper's way: the apriltag detector (full resolution,
# decimate 1) labels every frame it decodes, yolov8-dataset writes the YOLO pose data set.
#   build/bin/yolov8-dataset plugins/detectors/yolov8/train/autolabel_camera.yaml --labels detector \
#       --out data/real --split train --every 3 --set source.path=/path/to/flight.mp4
# Frames where the detector misses a marker get incomplete labels: review them (or keep only
# frames where every expected marker was found) before training on them.
camera:
  calibration: ../../../../pipelines/config/bebop2_camera.yaml
map: ../../../../pipelines/config/lab_wall_map.yaml
source:
  plugin: camera
  path: /dev/video0
detector:
  plugin: apriltag
  decimate: 1
  threads: 2
sinks:
  - {plugin: csv, path: /dev/null}

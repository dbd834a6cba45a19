# The YoloTag path on the simulated rectangular eight: the shipped YOLOv8 model finds the markers
# (OpenCV DNN, CPU; each found marker's code is then read at full resolution in its region,
# the network's class and corner keypoints where it does not decode), EPnP over all markers,
# 2nd-order Butterworth. See plugins/detectors/yolov8/README.md and docs/model.md.
#   yolotag-run pipelines/sim_yolov8_rect_eight.yaml
#   yolotag-run pipelines/sim_yolov8_rect_eight.yaml --set source.preset=hard --set detector.decode=false
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map.yaml
source:   {plugin: sim, trajectory: rect_eight, preset: paper, seed: 0}
# Map-guided tracking (docs/tracking.md): the network on the whole frame every 10th frame and
# where the prediction is not enough, the predicted markers decoded in their regions between;
# on the paper preset 3.3-4.5x the FPS of the full-frame search at the same poses (docs/model.md).
detector: {plugin: yolov8, model: ../plugins/detectors/yolov8/models/yolotag_n.onnx, threads: 2, track: true, full_every: 10}
solver:   {plugin: epnp}
filter:   {plugin: butterworth, order: 2, cutoff_hz: 2.0}
sinks:
  - {plugin: csv, path: ../out/sim_yolov8_rect_eight/poses.csv, detections_path: ../out/sim_yolov8_rect_eight/detections.csv,
     gt_markers_path: ../out/sim_yolov8_rect_eight/gt_markers.csv}

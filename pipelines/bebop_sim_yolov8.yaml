# The paper's method (YOLOv8 finds the markers) on a simulated Bebop2 over loopback. Start the
# simulator first:
#   build/bin/yolotag-bebop-sim --fly spiral_eight --preset paper --truth-csv out/bebop_sim_truth.csv &
#   build/bin/yolotag-run pipelines/bebop_sim_yolov8.yaml
#   build/bin/yolotag-eval out/bebop_sim_yolov8/poses.csv out/bebop_sim_truth.csv
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map.yaml
# Network rule: tests and shipped test pipelines talk to 127.0.0.1 only.
source:   {plugin: bebop, address: 127.0.0.1, timeout_ms: 1500, color: true}
# Map-guided tracking (docs/tracking.md): the network on the whole frame every 10th frame and
# where the prediction is not enough, the predicted markers decoded in their regions between;
# on the paper preset 3.3-4.5x the FPS of the full-frame search at the same poses (docs/model.md).
detector: {plugin: yolov8, model: ../plugins/detectors/yolov8/models/yolotag_n.onnx, threads: 2, track: true, full_every: 10}
solver:   {plugin: epnp}
# sample_hz: the stream's 30 fps. Estimated from the first frames' timestamps instead, a busy host
# that drops frames at the start (live: newest frame wins) can make the cutoff exceed Nyquist.
filter:   {plugin: butterworth, order: 2, cutoff_hz: 2.0, sample_hz: 30}
sinks:
  - {plugin: csv, path: ../out/bebop_sim_yolov8/poses.csv, detections_path: ../out/bebop_sim_yolov8/detections.csv}

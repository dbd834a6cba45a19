# Whole pipeline on a recorded flight: as replay_yolov8_agnostic.yaml, but a code no sampling read
# reads is read by likelihood over the whole code book (blurred_read: true), to measure what that
# adds on the blurred flights and what it costs (docs/model.md).
# The bag and output paths are set by plugins/detectors/yolov8/tools/bench_pipelines.sh.
name: replay_yolov8_agnostic_blurred
camera:
  calibration: ../config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: ../config/lab_wall_map.yaml
source: {plugin: bag, path: ../../out/bench_pipelines/flight.bag, gt_topic: /yolotag/ground_truth}
detector: {plugin: yolov8, model: ../../plugins/detectors/yolov8/models/yolotag_agnostic.onnx, blurred_read: true, threads: 2}
solver: {plugin: epnp}
filter: {plugin: butterworth, order: 2, cutoff_hz: 4.0}
sinks:
  - {plugin: csv, path: ../../out/bench_pipelines/yolov8_agnostic_blurred/poses.csv}

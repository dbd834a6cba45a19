# Whole pipeline on a recorded flight: as replay_yolov8_agnostic.yaml, but the code read through the
# network's corners bit by bit only (soft_read: false), to measure what the soft-decision read
# adds (docs/model.md).
# The bag and output paths are set by plugins/detectors/yolov8/tools/bench_pipelines.sh.
name: replay_yolov8_agnostic_bitread
camera:
  calibration: ../config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: ../config/lab_wall_map.yaml
source: {plugin: bag, path: ../../out/bench_pipelines/flight.bag, gt_topic: /yolotag/ground_truth}
detector: {plugin: yolov8, model: ../../plugins/detectors/yolov8/models/yolotag_agnostic.onnx, soft_read: false, threads: 2}
solver: {plugin: epnp}
filter: {plugin: butterworth, order: 2, cutoff_hz: 4.0}
sinks:
  - {plugin: csv, path: ../../out/bench_pipelines/yolov8_agnostic_bitread/poses.csv}

# The class-agnostic YOLOv8 model (models/yolotag_agnostic.onnx: one class, a marker of one of
# four families; family and id from decoding) at its sidecar's operating point (448x256,
# confidence 0.2) in the sim's lab whose markers carry ids 301-308; see docs/model.md.
#   yolotag-run pipelines/sim_yolov8_agnostic_ids301.yaml --set source.fps=5 --set source.duration_s=12
camera:
  calibration: config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: config/lab_wall_map_ids301.yaml
source:   {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 0}
detector: {plugin: yolov8, model: ../plugins/detectors/yolov8/models/yolotag_agnostic.onnx, threads: 2}
solver:   {plugin: epnp}
sinks:
  - {plugin: csv, path: ../out/sim_yolov8_agnostic_ids301/poses.csv,
     detections_path: ../out/sim_yolov8_agnostic_ids301/detections.csv,
     gt_markers_path: ../out/sim_yolov8_agnostic_ids301/gt_markers.csv}

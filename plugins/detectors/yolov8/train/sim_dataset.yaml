# The sim's lab as a data source for yolov8-dataset (train/make_sim_data.sh sets the
# trajectory, preset, seeds and flight variations with --set). The sink is never run by the
# tool; a pipeline file needs one.
camera:
  calibration: ../../../../pipelines/config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: ../../../../pipelines/config/lab_wall_map.yaml
source:
  plugin: sim
  trajectory: spiral_eight
  preset: paper
  fps: 30
  seed: 0
sinks:
  - {plugin: csv, path: /dev/null}

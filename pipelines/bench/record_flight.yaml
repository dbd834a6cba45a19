# Records one simulated flight into a ROS 1 bag (raw colour images, camera_info, ground truth)
# so that several pipelines can be timed on exactly the same frames, and the sim's true marker
# corners beside it (for recall): see cli/bench/replay_loop.sh. Trajectory, preset, seed and
# output paths are set by the script.
name: record_flight
camera:
  calibration: ../config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: ../config/lab_wall_map.yaml
source: {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 30001, texture_seed: 30001}
sinks:
  - {plugin: bag_record, path: ../../out/bench_pipelines/flight.bag, images: raw, pose_topic: "", detections_topic: ""}
  - {plugin: csv, path: ../../out/bench_pipelines/flight_frames.csv, gt_markers_path: ../../out/bench_pipelines/flight_gt_markers.csv}

# The closed loop end to end over the drone's protocol: the `bebop` source receives
# yolotag-bebop-sim's H.264 stream over ARSDK3 on 127.0.0.1, yolov8 + EPnP + the causal
# Butterworth localise it (the default closed-loop pipeline's stages, yolov8_butterworth.yaml),
# and the `controller` sink flies the simulated Bebop2 along the spiral eight through the
# source's link (PCMD at 40 Hz, take-off and landing). The simulator must fly by the commands it
# receives (`--fly commands`, its default) and write its truth CSV; run_bebop_loop.sh starts
# both, ends the run once the controller has landed and scores the flown path against the
# reference (docs/control.md, "Over the protocol").
# Network rule: loopback only; never the real drone's 192.168.42.1.
name: closed_loop_bebop_sim_yolov8_butterworth
camera:
  calibration: ../config/bebop2_camera.yaml
  mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}
map: ../config/lab_wall_map.yaml
# timeout_ms 3000: on a host shared with other work the simulator can stall for over 1.5 s
# (seen at load average 16 on 2 cores), which a 1500 ms timeout takes for a lost link.
source: {plugin: bebop, address: 127.0.0.1, timeout_ms: 3000, color: true}
detector:
  plugin: yolov8
  model: ../../plugins/detectors/yolov8/models/yolotag_n.onnx
  threads: 2
solver:
  plugin: epnp
filter:
  plugin: butterworth
  order: 2
  cutoff_hz: 5.0
  mode: causal
  sample_hz: 30      # the stream's rate: a live queue that drops frames at the start must not skew it
sinks:
  # The controller comes first: the csv sink then writes the reference of the same frame.
  - plugin: controller
    output: bebop
    vehicle_address: 127.0.0.1   # the source's address: its link is shared under it
    arm: true
    trajectory: spiral_eight
    # The loop's latency: capture -> pose at the controller (decode, yolov8, EPnP: median 15.6 ms
    # on an idle machine, docs/bebop.md; 150 ms at load average 20-25) + the link's 40 Hz PCMD
    # period (12.5 ms on average) +
    # the filter's group delay (45 ms) + the simulator's --video-latency-ms (run_bebop_loop.sh
    # passes 100 ms, so the loop's total is near the sim source's default 200 ms).
    latency_ms: 200
    log_path: ../../out/closed_loop/bebop_sim_yolov8_butterworth/controller.csv
  - {plugin: csv, path: ../../out/closed_loop/bebop_sim_yolov8_butterworth/poses.csv}

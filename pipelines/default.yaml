# The default pipeline of the README's first command: reads a generated H.264 video and writes
# one CSV row per frame (no detector yet: the simulated lab and the classic path replace this).
name: default
source:
  plugin: camera
  path: ../build/demo/clip.mp4
sinks:
  - plugin: csv
    path: ../out/default/poses.csv

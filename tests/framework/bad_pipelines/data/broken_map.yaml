markers:
  - id: 1
    position: [0, 6, 1]
    size: 0
    rpy_deg: [90, 0, 0]

# expect: camera_typo.yaml:4:3: camera.calibraton: unknown key 'calibraton' (did you mean 'calibration'?)
# expect: camera_typo.yaml:4:3: camera.calibration: missing 'calibration:'
camera:
  calibraton: ../../../pipelines/config/bebop2_camera.yaml
source: {plugin: test_source}
sinks: [{plugin: csv, path: out.csv}]

# expect: missing_calibration.yaml:2:23: camera.calibration: no such file:
camera: {calibration: config/nope.yaml}
source: {plugin: test_source}
sinks: [{plugin: csv, path: out.csv}]

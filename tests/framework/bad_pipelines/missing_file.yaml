# expect: missing_file.yaml:6:10: detector.model: no such file or directory:
# expect: bad_pipelines/models/absent.onnx
source: {plugin: test_source}
detector:
  plugin: test_detector
  model: models/absent.onnx
sinks: [{plugin: csv, path: out.csv}]

# expect: list_size.yaml:5:11: detector.offset: expected 2 elements, got 3
source: {plugin: test_source}
detector:
  plugin: test_detector
  offset: [1, 2, 3]
sinks: [{plugin: csv, path: out.csv}]

# expect: out_of_range.yaml:5:13: detector.decimate: value 0 is out of range: int in [1, 8]
source: {plugin: test_source}
detector:
  plugin: test_detector
  decimate: 0
sinks: [{plugin: csv, path: out.csv}]

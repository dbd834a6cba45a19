# expect: bad_bool.yaml:5:11: detector.refine: expected true or false, got 'maybe'
source: {plugin: test_source}
detector:
  plugin: test_detector
  refine: maybe
sinks: [{plugin: csv, path: out.csv}]

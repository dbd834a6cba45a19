# expect: wrong_type_int.yaml:5:13: detector.decimate: expected an integer, got 'two' (int in [1, 8])
source: {plugin: test_source}
detector:
  plugin: test_detector
  decimate: two
sinks: [{plugin: csv, path: out.csv}]

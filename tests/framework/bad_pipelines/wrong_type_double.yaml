# A quoted number is text, not a number.
# expect: wrong_type_double.yaml:6:14: detector.threshold: expected a finite number, got '0.5'
source: {plugin: test_source}
detector:
  plugin: test_detector
  threshold: "0.5"
sinks: [{plugin: csv, path: out.csv}]

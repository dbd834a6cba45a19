# Every problem is reported in one go.
# expect: many_errors.yaml:9:13: detector.decimate: value 12 is out of range
# expect: many_errors.yaml:10:11: detector.refine: expected true or false
# expect: many_errors.yaml:13:5: sinks.0.pat: unknown key 'pat' for plugin 'csv' (did you mean 'path'?)
# expect: many_errors.yaml:12:5: sinks.0.path: missing required key 'path'
source: {plugin: test_source, count: 5}
detector:
  plugin: test_detector
  decimate: 12
  refine: yes please
sinks:
  - plugin: csv
    pat: out.csv

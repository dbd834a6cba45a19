# expect: wrong_kind.yaml:3:20: detector.plugin: plugin 'csv' is a sink, not a detector; available detectors:
source: {plugin: test_source}
detector: {plugin: csv, path: x.csv}
sinks: [{plugin: csv, path: out.csv}]

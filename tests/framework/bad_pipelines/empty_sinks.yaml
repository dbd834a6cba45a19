# expect: empty_sinks.yaml:3:8: sinks: expected a non-empty list of sinks
source: {plugin: test_source}
sinks: []

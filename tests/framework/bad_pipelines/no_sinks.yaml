# expect: sinks: missing required key 'sinks' (a list; available sinks:
source: {plugin: test_source}

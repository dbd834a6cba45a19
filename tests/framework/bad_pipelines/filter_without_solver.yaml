# expect: filter_without_solver.yaml:4:9: filter: a filter smooths poses: it needs a 'solver:'
source: {plugin: test_source}
detector: {plugin: test_detector}
filter: {plugin: none}
sinks: [{plugin: csv, path: out.csv}]

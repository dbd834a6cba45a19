# expect: needs_map.yaml:4:9: solver: plugin 'test_solver' needs a landmark map: add 'map: FILE'
source: {plugin: test_source}
detector: {plugin: test_detector}
solver: {plugin: test_solver}
sinks: [{plugin: csv, path: out.csv}]

# The map file's own error is reported at its own file and line.
# expect: broken_map.yaml:4:11: markers.0.size: must be > 0 (metres)
map: data/broken_map.yaml
source: {plugin: test_source}
sinks: [{plugin: csv, path: out.csv}]

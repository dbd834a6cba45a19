# expect: solver_without_detector.yaml:4:9: solver: a solver needs a detector: add 'detector:'
map: ../../../pipelines/config/lab_wall_map.yaml
source: {plugin: test_source}
solver: {plugin: test_solver}
sinks: [{plugin: csv, path: out.csv}]

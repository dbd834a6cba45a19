# expect: yaml_syntax.yaml:3:6: YAML syntax error: end of map flow not found
source: {plugin: test_source
sinks:
  - {plugin: csv, path: out.csv}

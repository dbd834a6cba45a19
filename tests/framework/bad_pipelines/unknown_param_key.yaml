# expect: unknown_param_key.yaml:6:5: sinks.0.pth: unknown key 'pth' for plugin 'csv' (did you mean 'path'?)
# expect: unknown_param_key.yaml:5:5: sinks.0.path: missing required key 'path' for plugin 'csv'
source: {plugin: test_source}
sinks:
  - plugin: csv
    pth: out.csv

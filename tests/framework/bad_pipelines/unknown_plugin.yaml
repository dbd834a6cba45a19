# expect: unknown_plugin.yaml:4:11: source.plugin: unknown source plugin 'camra'; available sources:
# expect: (did you mean 'camera'?)
source:
  plugin: camra
  path: frames/
sinks: [{plugin: csv, path: out.csv}]

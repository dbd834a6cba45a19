# expect: missing_plugin_key.yaml:3:3: source.plugin: missing 'plugin:' (the source to use; available:
source:
  path: frames/
sinks: [{plugin: csv, path: out.csv}]

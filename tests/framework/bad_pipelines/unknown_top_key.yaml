# A typo in a top-level key: reported with a suggestion, and the real key is then missing.
# expect: unknown_top_key.yaml:5:1: sink: unknown top-level key 'sink' (did you mean 'sinks'?)
# expect: missing required key 'sinks'
source: {plugin: test_source}
sink:
  - {plugin: csv, path: out.csv}

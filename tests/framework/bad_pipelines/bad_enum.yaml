# expect: bad_enum.yaml:5:11: detector.family: value 'tag36h12' is not one of {tag36h11, tag25h9}
source: {plugin: test_source}
detector:
  plugin: test_detector
  family: tag36h12
sinks: [{plugin: csv, path: out.csv}]

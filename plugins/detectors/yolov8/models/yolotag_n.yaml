# Sidecar of the ONNX model beside it: read by the yolov8 detector plugin.
format: yolotag-raw-v1
input:
  width: 448
  height: 256
  channels: bgr
  scale: 0.00392156862745098
  letterbox_pad: 114
nc: 8
reg_max: 8
nkpt: 4
strides:
- 8
- 16
- 32
outputs:
- box8
- cls8
- kpt8
- box16
- cls16
- kpt16
- box32
- cls32
- kpt32
ids:
- 1
- 2
- 3
- 4
- 5
- 6
- 7
- 8
names:
- tag36h11_1
- tag36h11_2
- tag36h11_3
- tag36h11_4
- tag36h11_5
- tag36h11_6
- tag36h11_7
- tag36h11_8
family: tag36h11
conf: 0.5
train:
  width: 0.125
  depth: 0.33
  imgsz:
  - 448
  - 256
  epochs: 3
val_metrics:
  images: 300
  targets: 2065
  map50: 0.9945
  map: 0.8788
  precision: 0.9955
  recall: 0.9734
  corner_err_px: 1.6291
  corner_err_p95_px: 4.4016
  epoch: 2
  it: 804
  train_hours: 0.8725
  val_s: 15.8856

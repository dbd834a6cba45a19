# Sidecar of the ONNX model beside it: read by the yolov8 detector plugin.
format: yolotag-raw-v1
input:
  width: 448
  height: 256
  channels: bgr
  scale: 0.00392156862745098
  letterbox_pad: 114
nc: 1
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
class_agnostic: true
names:
- marker
families:
- tag36h11
- tag25h9
- tag16h5
- tagStandard41h12
family: tag36h11
conf: 0.5
train:
  width: 0.125
  depth: 0.33
  imgsz:
  - 448
  - 256
  epochs: 28
val_metrics:
  images: 300
  targets: 1098
  map50: 0.7657
  map: 0.6
  precision: 0.8541
  recall: 0.6239
  corner_err_px: 8.6981
  corner_err_p95_px: 30.9224
  epoch: 28
  it: 7000
  train_hours: 1.144
  val_s: 3.5144

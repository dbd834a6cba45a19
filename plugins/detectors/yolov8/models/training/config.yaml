data:
- /work/wt-yolo/plugins/detectors/yolov8/train/data/sim
val_data: null
imgsz:
- 448
- 256
nc: 8
ids:
- 1
- 2
- 3
- 4
- 5
- 6
- 7
- 8
width: 0.125
depth: 0.33
reg_max: 8
nkpt: 4
epochs: 4
batch: 16
lr0: 0.002
lrf: 0.05
weight_decay: 0.0005
warmup_iters: 300
ema_decay: 0.9999
ema_tau: 500
threads: 2
seed: 0
save_every: 100
log_every: 10
val_images: 300
max_train_images: 0
time_limit_h: 0
conf_thr: 0.5
aug:
  mosaic: 0.5
  affine: 0.8
  degrees: 5.0
  translate: 0.1
  scale:
  - 0.7
  - 1.4
  shear: 2.0
  perspective: 0.0003
  hsv: 0.8
  blur: 0.3
  noise: 0.3
loss:
  box: 7.5
  cls: 0.5
  dfl: 1.5
  pose: 12.0
  kobj: 1.0

data: []
val_data:
- /work/main/data/agnostic/val_0000000
imgsz:
- 448
- 256
nc: 1
ids: null
width: 0.125
depth: 0.33
reg_max: 8
nkpt: 4
epochs: 8
batch: 16
lr0: 0.0006
lrf: 0.05
weight_decay: 0.0005
warmup_iters: 50
ema_decay: 0.9999
ema_tau: 500
threads: 2
seed: 0
save_every: 50
log_every: 10
val_images: 300
max_train_images: 12000
time_limit_h: 0
conf_thr: 0.5
names:
- marker
data_glob:
- /work/main/data/agnostic/train_*
- /work/main/data/agnostic/sim_train_*
epoch_iters: 250
save_every_s: 300
canonical_corners: true
merge_classes: true
families:
- tag36h11
- tag25h9
- tag16h5
- tagStandard41h12
init_from: /work/main/plugins/detectors/yolov8/models/training_agnostic3_relu/best.pt
act: relu
aug:
  mosaic: 0.4
  affine: 0.7
  degrees: 180.0
  translate: 0.1
  scale:
  - 0.6
  - 1.5
  shear: 2.0
  perspective: 0.0003
  hsv: 0.8
  blur: 0.15
  noise: 0.15
  kpt_outside: true
loss:
  box: 7.5
  cls: 0.5
  dfl: 1.5
  pose: 12.0
  kobj: 1.0

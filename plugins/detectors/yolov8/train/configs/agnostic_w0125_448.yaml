# Class-agnostic marker detector: the class is the marker's family (train/gen/apriltag_lib.py
# FAMILIES), the id is decoded from the code; 4 corner keypoints. YOLOv8 layout at width 0.125,
# depth 0.33, reg_max 8, 448x256, from scratch on the generator's data (train/gen/generate.py).
# Start or resume (the same command; see train/train_agnostic.sh and docs/model.md):
#   bash plugins/detectors/yolov8/train/train_agnostic.sh
data: []
data_glob: [../../../../../data/agnostic/train_*]     # chunks appear while training runs
val_data: [../../../../../data/agnostic/val_0000000]
imgsz: [448, 256]
nc: 4
names: [tag36h11, tag25h9, tag16h5, tagStandard41h12]
ids: null
width: 0.125
depth: 0.33
reg_max: 8
nkpt: 4
epochs: 60          # x 250 iterations x 16 images = 240,000 samples; the LR schedule's length
epoch_iters: 250
batch: 16
lr0: 0.002
lrf: 0.05
warmup_iters: 300
ema_tau: 500
threads: 2
save_every: 50
save_every_s: 300   # and at least every 5 minutes
log_every: 10
val_images: 300
max_train_images: 10000   # RAM: 10,000 x 448x256x3 = 3.4 GB
conf_thr: 0.5
canonical_corners: true   # image-based corner order; the decode finds the tag's rotation
# the generator already rotates (0-360), tilts, blurs and adds noise; data.py's augmentations
# add mosaic, any rotation (corners are the marker's own, so rotating keeps them right) and scale
aug: {mosaic: 0.4, affine: 0.7, degrees: 180.0, translate: 0.1, scale: [0.6, 1.5], shear: 2.0,
      perspective: 0.0003, hsv: 0.8, blur: 0.15, noise: 0.15}

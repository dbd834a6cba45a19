# The shipped model's training config: YOLOv8 layout at width 0.125 (1/2 of yolov8n's),
# depth 0.33, 4 corner keypoints, trained from scratch at 448x256 on the sim's data.
#   nohup nice /usr/bin/python3 train.py --config configs/yolotag_w0125_448.yaml --out runs/w0125_448 \
#     > runs/w0125_448.stdout 2>&1 &
data: [../data/sim]
imgsz: [448, 256]
nc: 8
ids: [1, 2, 3, 4, 5, 6, 7, 8]
width: 0.125
depth: 0.33
reg_max: 8
nkpt: 4
epochs: 3     # the shipped run: 1 epoch on the first 3,744 frames, then 2 on all 9,128 (docs/model.md)
batch: 16
lr0: 0.002
lrf: 0.05
warmup_iters: 300
ema_tau: 500
threads: 2
save_every: 100
log_every: 10
val_images: 300
conf_thr: 0.5
aug: {mosaic: 0.5, affine: 0.8, degrees: 5.0, translate: 0.1, scale: [0.7, 1.4], shear: 2.0,
      perspective: 0.0003, hsv: 0.8, blur: 0.3, noise: 0.3}

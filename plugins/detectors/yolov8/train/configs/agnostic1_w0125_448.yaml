# One-class marker detector: class 0 is "a marker of one of `families`", the family and the id
# come from decoding in the configured family (the plugin), never from the network. Started from
# the four-class run's best EMA weights (agnostic_w0125_448.yaml, its class channels averaged),
# on the generator's chunks and the sim's rooms. Start or resume:
#   bash plugins/detectors/yolov8/train/train_agnostic.sh
data: []
data_glob: [../../../../../data/agnostic/train_*, ../../../../../data/agnostic/sim_train_*]
val_data: [../../../../../data/agnostic/val_0000000]
imgsz: [448, 256]
nc: 1
names: [marker]
families: [tag36h11, tag25h9, tag16h5, tagStandard41h12]
merge_classes: true
init_from: ../../models/training_agnostic/best.pt
ids: null
width: 0.125
depth: 0.33
reg_max: 8
nkpt: 4
epochs: 28          # x 250 iterations x 16 images = 112,000 samples; the LR schedule's length
epoch_iters: 250
batch: 16
lr0: 0.0015
lrf: 0.05
warmup_iters: 100
ema_tau: 500
threads: 2
save_every: 50
save_every_s: 300   # and at least every 5 minutes
log_every: 10
val_images: 300
max_train_images: 12000   # RAM: 12,000 x 448x256x3 = 4.1 GB
conf_thr: 0.5
canonical_corners: true   # image-based corner order; the decode finds the tag's rotation
aug: {mosaic: 0.4, affine: 0.7, degrees: 180.0, translate: 0.1, scale: [0.6, 1.5], shear: 2.0,
      perspective: 0.0003, hsv: 0.8, blur: 0.15, noise: 0.15}

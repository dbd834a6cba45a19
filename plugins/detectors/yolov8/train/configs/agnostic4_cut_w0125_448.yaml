# Cut markers: the shipped ReLU model (agnostic3_relu_w0125_448.yaml's best EMA weights) fine-tuned
# with the keypoint loss also on the corners that lie outside the image (aug.kpt_outside: their
# true positions are in the generator's labels), so that a marker cut by the image's edge has
# its hidden corners predicted where they are. Same data and augmentation otherwise. Start or resume:
#   RUN=agnostic4_cut_w0125_448 bash plugins/detectors/yolov8/train/train_agnostic.sh
data: []
data_glob: [../../../../../data/agnostic/train_*, ../../../../../data/agnostic/sim_train_*]
val_data: [../../../../../data/agnostic/val_0000000]
imgsz: [448, 256]
nc: 1
names: [marker]
families: [tag36h11, tag25h9, tag16h5, tagStandard41h12]
merge_classes: true
init_from: ../../models/training_agnostic3_relu/best.pt
act: relu
ids: null
width: 0.125
depth: 0.33
reg_max: 8
nkpt: 4
epochs: 8           # x 250 iterations x 16 images = 32,000 samples
epoch_iters: 250
batch: 16
lr0: 0.0006
lrf: 0.05
warmup_iters: 50
ema_tau: 500
threads: 2
save_every: 50
save_every_s: 300   # and at least every 5 minutes
log_every: 10
val_images: 300
max_train_images: 12000   # RAM: 12,000 x 448x256x3 = 4.1 GB; a random 12,000 of the 19,662
conf_thr: 0.5
canonical_corners: true   # image-based corner order; the decode finds the tag's rotation
aug: {mosaic: 0.4, affine: 0.7, degrees: 180.0, translate: 0.1, scale: [0.6, 1.5], shear: 2.0,
      perspective: 0.0003, hsv: 0.8, blur: 0.15, noise: 0.15, kpt_outside: true}

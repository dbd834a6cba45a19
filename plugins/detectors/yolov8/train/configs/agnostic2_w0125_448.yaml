# The second one-class run: the first one-class run's final EMA weights (agnostic1_w0125_448.yaml)
# fine-tuned on its data plus 4,000 generated images with more tagStandard41h12 (generator
# profile train_41h12: 45 % of the markers instead of 25 %; chunks train_0012000 on), the family
# that run found least. Start or resume:
#   RUN=agnostic2_w0125_448 bash plugins/detectors/yolov8/train/train_agnostic.sh
data: []
data_glob: [../../../../../data/agnostic/train_*, ../../../../../data/agnostic/sim_train_*]
val_data: [../../../../../data/agnostic/val_0000000]
imgsz: [448, 256]
nc: 1
names: [marker]
families: [tag36h11, tag25h9, tag16h5, tagStandard41h12]
merge_classes: true
init_from: ../../models/training_agnostic1/best.pt
ids: null
width: 0.125
depth: 0.33
reg_max: 8
nkpt: 4
epochs: 12          # x 250 iterations x 16 images = 48,000 samples
epoch_iters: 250
batch: 16
lr0: 0.0008
lrf: 0.05
warmup_iters: 50
ema_tau: 500
threads: 2
save_every: 50
save_every_s: 300   # and at least every 5 minutes
log_every: 10
val_images: 300
max_train_images: 20000   # RAM: 20,000 x 448x256x3 = 6.9 GB
conf_thr: 0.5
canonical_corners: true   # image-based corner order; the decode finds the tag's rotation
aug: {mosaic: 0.4, affine: 0.7, degrees: 180.0, translate: 0.1, scale: [0.6, 1.5], shear: 2.0,
      perspective: 0.0003, hsv: 0.8, blur: 0.15, noise: 0.15}

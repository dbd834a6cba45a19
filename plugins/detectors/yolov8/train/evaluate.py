"""Validation: NMS, mAP50 and mAP50-95 (COCO-style 101-point interpolation, as ultralytics),
precision and recall at one confidence threshold, and the corner error of the keypoints in
original-image pixels."""
import numpy as np
import torch

from model import decode


def box_iou_matrix(a, b):
    """IoU between every row of a [N, 4] and b [M, 4] (xyxy), numpy."""
    if len(a) == 0 or len(b) == 0:
        return np.zeros((len(a), len(b)))
    tl = np.maximum(a[:, None, :2], b[None, :, :2])
    br = np.minimum(a[:, None, 2:], b[None, :, 2:])
    inter = np.clip(br - tl, 0, None).prod(-1)
    aa = (a[:, 2:] - a[:, :2]).clip(0).prod(-1)
    ab = (b[:, 2:] - b[:, :2]).clip(0).prod(-1)
    return inter / (aa[:, None] + ab[None] - inter + 1e-9)


def nms(boxes, scores, iou_thres):
    """Greedy NMS, numpy; returns kept indices in score order."""
    order = np.argsort(-scores)
    keep = []
    while len(order):
        i = order[0]
        keep.append(i)
        if len(order) == 1:
            break
        iou = box_iou_matrix(boxes[i:i + 1], boxes[order[1:]])[0]
        order = order[1:][iou <= iou_thres]
    return np.array(keep, np.int64)


def postprocess(boxes, scores, kpts, conf=0.25, iou=0.5, max_det=100, class_aware=True):
    """One image: boxes [N, 4], scores [N, nc], kpts [N, K, 3] or None (numpy) ->
    detections [D, 6 + 3K] (x1, y1, x2, y2, score, class, keypoints...)."""
    cls = scores.argmax(1)
    sc = scores[np.arange(len(cls)), cls]
    m = sc > conf
    b, s, c = boxes[m], sc[m], cls[m]
    k = kpts[m].reshape(m.sum(), -1) if kpts is not None else np.zeros((m.sum(), 0))
    if len(b) == 0:
        return np.zeros((0, 6 + k.shape[1]), np.float32)
    offset = (c[:, None] * 10000.0) if class_aware else 0.0
    keep = nms(b + offset, s, iou)[:max_det]
    return np.concatenate([b[keep], s[keep, None], c[keep, None].astype(np.float32), k[keep]], 1)


def compute_ap(recall, precision):
    mrec = np.concatenate(([0.0], recall, [1.0]))
    mpre = np.concatenate(([1.0], precision, [0.0]))
    mpre = np.flip(np.maximum.accumulate(np.flip(mpre)))
    x = np.linspace(0, 1, 101)
    return np.trapz(np.interp(x, mrec, mpre), x)


def ap_per_class(tp, conf, pred_cls, target_cls):
    """tp [N, 10] bools for IoU 0.5:0.95; returns AP [nc_present, 10]."""
    i = np.argsort(-conf)
    tp, conf, pred_cls = tp[i], conf[i], pred_cls[i]
    classes = np.unique(target_cls)
    ap = np.zeros((len(classes), tp.shape[1]))
    for ci, c in enumerate(classes):
        m = pred_cls == c
        n_gt = (target_cls == c).sum()
        if m.sum() == 0 or n_gt == 0:
            continue
        fpc = (1 - tp[m]).cumsum(0)
        tpc = tp[m].cumsum(0)
        rec = tpc / (n_gt + 1e-16)
        pre = tpc / (tpc + fpc)
        for j in range(tp.shape[1]):
            ap[ci, j] = compute_ap(rec[:, j], pre[:, j])
    return ap


def match(det, gt, iou_thr):
    """Greedy match of detections (score-sorted) to ground truths of the same class.
    Returns for each detection the matched gt index or -1."""
    out = -np.ones(len(det), np.int64)
    if len(det) == 0 or len(gt) == 0:
        return out
    iou = box_iou_matrix(det[:, :4], gt[:, 1:5])
    used = np.zeros(len(gt), bool)
    for d in np.argsort(-det[:, 4]):
        cand = np.where((gt[:, 0] == det[d, 5]) & ~used & (iou[d] >= iou_thr))[0]
        if len(cand):
            g = cand[np.argmax(iou[d, cand])]
            used[g] = True
            out[d] = g
    return out


@torch.no_grad()
def evaluate(model, ds, conf_thr=0.25, iou_nms=0.6, batch=16, max_images=0, log=None):
    """Returns a dict of metrics over the data set `ds` (RamDataset)."""
    model.eval()
    n = len(ds) if not max_images else min(max_images, len(ds))
    iouv = np.linspace(0.5, 0.95, 10)
    stats = []  # (tp[10], conf, cls) per detection, at conf 0.001
    target_cls = []
    tp_thr = fp_thr = n_gt = 0
    corner_err = []
    for s in range(0, n, batch):
        idx = list(range(s, min(s + batch, n)))
        x = torch.from_numpy(ds.images[idx]).permute(0, 3, 1, 2).float().div_(255.0)
        x = x.contiguous(memory_format=torch.channels_last)
        boxes, scores, kpts = decode(model(x), model.nc, model.reg_max, model.nkpt, model.strides)
        boxes, scores = boxes.numpy(), scores.numpy()
        kpts = kpts.numpy() if kpts is not None else None
        for j, i in enumerate(idx):
            gt = ds.labels[i]
            target_cls.append(gt[:, 0])
            det = postprocess(boxes[j], scores[j], kpts[j] if kpts is not None else None, conf=0.001, iou=iou_nms)
            # mAP statistics
            tp = np.zeros((len(det), 10), bool)
            if len(det) and len(gt):
                iou = box_iou_matrix(det[:, :4], gt[:, 1:5])
                correct_cls = det[:, 5:6] == gt[None, :, 0]
                for t, thr in enumerate(iouv):
                    used = np.zeros(len(gt), bool)
                    for d in np.argsort(-det[:, 4]):
                        cand = np.where(correct_cls[d] & ~used & (iou[d] >= thr))[0]
                        if len(cand):
                            used[cand[np.argmax(iou[d, cand])]] = True
                            tp[d, t] = True
            stats.append((tp, det[:, 4], det[:, 5]))
            # at the operating threshold
            dt = det[det[:, 4] >= conf_thr]
            mt = match(dt, gt, 0.5)
            tp_thr += int((mt >= 0).sum())
            fp_thr += int((mt < 0).sum())
            n_gt += len(gt)
            if model.nkpt:
                r = ds.scales[i]
                for d, g in enumerate(mt):
                    if g < 0:
                        continue
                    pk = dt[d, 6:].reshape(-1, 3)[:, :2]
                    gk = gt[g, 5:].reshape(-1, 3)
                    v = gk[:, 2] > 0
                    if v.any():
                        corner_err += list(np.linalg.norm(pk[v] - gk[v, :2], axis=1) / r)
    tp = np.concatenate([s[0] for s in stats], 0) if stats else np.zeros((0, 10), bool)
    confs = np.concatenate([s[1] for s in stats]) if stats else np.zeros(0)
    pcls = np.concatenate([s[2] for s in stats]) if stats else np.zeros(0)
    tcls = np.concatenate(target_cls) if target_cls else np.zeros(0)
    ap = ap_per_class(tp.astype(np.float64), confs, pcls, tcls) if len(tcls) else np.zeros((1, 10))
    model.train()
    return dict(images=n, targets=int(n_gt), map50=float(ap[:, 0].mean()), map=float(ap.mean()),
                precision=tp_thr / max(tp_thr + fp_thr, 1), recall=tp_thr / max(n_gt, 1),
                corner_err_px=float(np.mean(corner_err)) if corner_err else float("nan"),
                corner_err_p95_px=float(np.percentile(corner_err, 95)) if corner_err else float("nan"))

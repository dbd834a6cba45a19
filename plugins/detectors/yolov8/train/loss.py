"""YOLOv8 loss: task-aligned assigner, BCE classification, CIoU + DFL box loss, and an
OKS-style keypoint loss with a BCE visibility term (ultralytics v8 pose loss, re-written)."""
import math

import torch
import torch.nn as nn
import torch.nn.functional as F

from model import dist2bbox, flatten_outputs, make_anchors


def box_iou_ciou(b1, b2, eps=1e-7):
    """CIoU of matching rows of two xyxy box sets [..., 4]."""
    b1_x1, b1_y1, b1_x2, b1_y2 = b1.unbind(-1)
    b2_x1, b2_y1, b2_x2, b2_y2 = b2.unbind(-1)
    w1, h1 = b1_x2 - b1_x1, (b1_y2 - b1_y1).clamp(min=eps)
    w2, h2 = b2_x2 - b2_x1, (b2_y2 - b2_y1).clamp(min=eps)
    inter = (torch.min(b1_x2, b2_x2) - torch.max(b1_x1, b2_x1)).clamp(0) * \
            (torch.min(b1_y2, b2_y2) - torch.max(b1_y1, b2_y1)).clamp(0)
    union = w1 * h1 + w2 * h2 - inter + eps
    iou = inter / union
    cw = torch.max(b1_x2, b2_x2) - torch.min(b1_x1, b2_x1)
    ch = torch.max(b1_y2, b2_y2) - torch.min(b1_y1, b2_y1)
    c2 = cw ** 2 + ch ** 2 + eps
    rho2 = ((b2_x1 + b2_x2 - b1_x1 - b1_x2) ** 2 + (b2_y1 + b2_y2 - b1_y1 - b1_y2) ** 2) / 4
    v = (4 / math.pi ** 2) * (torch.atan(w2 / h2) - torch.atan(w1 / h1)).pow(2)
    with torch.no_grad():
        alpha = v / (v - iou + (1 + eps))
    return iou - (rho2 / c2 + v * alpha)


def box_iou_plain(b1, b2, eps=1e-7):
    """IoU of matching rows [..., 4] (xyxy)."""
    inter = (torch.min(b1[..., 2], b2[..., 2]) - torch.max(b1[..., 0], b2[..., 0])).clamp(0) * \
            (torch.min(b1[..., 3], b2[..., 3]) - torch.max(b1[..., 1], b2[..., 1])).clamp(0)
    a1 = (b1[..., 2] - b1[..., 0]).clamp(0) * (b1[..., 3] - b1[..., 1]).clamp(0)
    a2 = (b2[..., 2] - b2[..., 0]).clamp(0) * (b2[..., 3] - b2[..., 1]).clamp(0)
    return inter / (a1 + a2 - inter + eps)


class TaskAlignedAssigner(nn.Module):
    """Assigns ground truths to anchors by the alignment metric s^alpha * IoU^beta, topk per
    ground truth among anchors whose centre lies inside it; an anchor claimed by several
    ground truths keeps the one with the highest IoU (TOOD, as in YOLOv8)."""

    def __init__(self, topk=10, num_classes=80, alpha=0.5, beta=6.0, eps=1e-9):
        super().__init__()
        self.topk, self.nc, self.alpha, self.beta, self.eps = topk, num_classes, alpha, beta, eps

    @torch.no_grad()
    def forward(self, pd_scores, pd_bboxes, anc_points, gt_labels, gt_bboxes, mask_gt):
        """pd_scores [B, N, nc] (sigmoid), pd_bboxes [B, N, 4] xyxy pixels, anc_points [N, 2]
        pixels, gt_labels [B, M, 1], gt_bboxes [B, M, 4], mask_gt [B, M, 1]."""
        bs, n_max = gt_bboxes.shape[:2]
        device = pd_scores.device
        na = pd_bboxes.shape[1]
        if n_max == 0:
            return (torch.zeros(bs, na, 4, device=device), torch.zeros(bs, na, self.nc, device=device),
                    torch.zeros(bs, na, dtype=torch.bool, device=device),
                    torch.zeros(bs, na, dtype=torch.long, device=device))

        # Anchor centres inside each ground truth box: [B, M, N]
        lt = anc_points[None, None] - gt_bboxes[:, :, None, :2]
        rb = gt_bboxes[:, :, None, 2:] - anc_points[None, None]
        mask_in_gts = torch.cat((lt, rb), -1).amin(-1).gt_(self.eps)

        # Alignment metric
        mask = (mask_in_gts * mask_gt).bool()
        overlaps = torch.zeros(bs, n_max, na, device=device, dtype=pd_bboxes.dtype)
        bbox_scores = torch.zeros(bs, n_max, na, device=device, dtype=pd_scores.dtype)
        ind_b = torch.arange(bs, device=device).view(-1, 1).expand(-1, n_max)
        labels = gt_labels.long().squeeze(-1)
        scores_for_gt = pd_scores[ind_b, :, labels]  # [B, M, N]
        bbox_scores[mask] = scores_for_gt[mask]
        pd = pd_bboxes.unsqueeze(1).expand(-1, n_max, -1, -1)[mask]
        gt = gt_bboxes.unsqueeze(2).expand(-1, -1, na, -1)[mask]
        overlaps[mask] = box_iou_ciou(gt, pd).clamp_(0)
        align_metric = bbox_scores.pow(self.alpha) * overlaps.pow(self.beta)

        # Top k anchors per ground truth
        topk = min(self.topk, na)
        topk_metrics, topk_idxs = torch.topk(align_metric, topk, dim=-1, largest=True)
        topk_mask = mask_gt.expand(-1, -1, topk).bool()
        topk_idxs.masked_fill_(~topk_mask, 0)
        count = torch.zeros(align_metric.shape, dtype=torch.int8, device=device)
        ones = torch.ones_like(topk_idxs[:, :, :1], dtype=torch.int8)
        for k in range(topk):
            count.scatter_add_(-1, topk_idxs[:, :, k:k + 1], ones)
        count.masked_fill_(count > 1, 0)
        mask_topk = count.to(align_metric.dtype)
        mask_pos = mask_topk * mask_in_gts * mask_gt

        # One ground truth per anchor: the highest IoU
        fg_mask = mask_pos.sum(-2)
        if fg_mask.max() > 1:
            multi = (fg_mask.unsqueeze(1) > 1).expand(-1, n_max, -1)
            max_idx = overlaps.argmax(1)
            is_max = torch.zeros(mask_pos.shape, dtype=mask_pos.dtype, device=device)
            is_max.scatter_(1, max_idx.unsqueeze(1), 1)
            mask_pos = torch.where(multi, is_max, mask_pos).float()
            fg_mask = mask_pos.sum(-2)
        target_gt_idx = mask_pos.argmax(-2)  # [B, N]

        # Targets
        batch_ind = torch.arange(bs, dtype=torch.int64, device=device)[..., None]
        flat_idx = target_gt_idx + batch_ind * n_max
        target_labels = gt_labels.long().flatten()[flat_idx].clamp_(0)
        target_bboxes = gt_bboxes.view(-1, 4)[flat_idx]
        target_scores = F.one_hot(target_labels, self.nc).float()
        fg_bool = fg_mask > 0
        target_scores = torch.where(fg_bool[..., None], target_scores, torch.zeros_like(target_scores))

        # Normalise the one-hot scores by the alignment metric (as in TOOD)
        align_metric = align_metric * mask_pos
        pos_align = align_metric.amax(-1, keepdim=True)
        pos_overlaps = (overlaps * mask_pos).amax(-1, keepdim=True)
        norm = (align_metric * pos_overlaps / (pos_align + self.eps)).amax(-2).unsqueeze(-1)
        target_scores = target_scores * norm
        return target_bboxes, target_scores, fg_bool, target_gt_idx


class YoloLoss:
    """Total loss for a batch. Targets: a [T, 6 + 3K] tensor of (image index, class, x1, y1,
    x2, y2, kx1, ky1, kv1, ...) in input pixels."""

    def __init__(self, model, box=7.5, cls=0.5, dfl=1.5, pose=12.0, kobj=1.0, topk=10):
        self.nc, self.reg_max, self.nkpt = model.nc, model.reg_max, model.nkpt
        self.strides = model.strides
        self.gains = dict(box=box, cls=cls, dfl=dfl, pose=pose, kobj=kobj)
        self.assigner = TaskAlignedAssigner(topk=topk, num_classes=self.nc)
        self.bce = nn.BCEWithLogitsLoss(reduction="none")
        self.proj = torch.arange(self.reg_max, dtype=torch.float32)
        self.sigmas = torch.full((max(self.nkpt, 1),), 1.0 / max(self.nkpt, 1))

    def _pad_targets(self, targets, bs):
        width = targets.shape[1] - 1
        counts = torch.bincount(targets[:, 0].long(), minlength=bs) if len(targets) else torch.zeros(bs, dtype=torch.long)
        m = int(counts.max()) if len(targets) else 0
        out = torch.zeros(bs, m, width)
        mask = torch.zeros(bs, m, 1)
        for b in range(bs):
            rows = targets[targets[:, 0] == b, 1:]
            out[b, :len(rows)] = rows
            mask[b, :len(rows)] = 1
        return out, mask

    def __call__(self, out, targets):
        box_d, cls_l, kpt_r, hw = flatten_outputs(out, self.nc, self.reg_max, self.nkpt)
        bs = box_d.shape[0]
        anchors, stride = make_anchors(hw, self.strides, box_d.device, box_d.dtype)
        b, n, _ = box_d.shape
        pred_dist = box_d.view(b, n, 4, self.reg_max).softmax(-1)
        pred_ltrb = (pred_dist * self.proj).sum(-1)
        pred_bboxes = dist2bbox(pred_ltrb, anchors)  # grid units

        gt, mask_gt = self._pad_targets(targets, bs)
        gt_labels, gt_bboxes = gt[..., :1], gt[..., 1:5]
        target_bboxes, target_scores, fg, gt_idx = self.assigner(
            cls_l.detach().sigmoid(), (pred_bboxes.detach() * stride).type(gt_bboxes.dtype),
            anchors * stride, gt_labels, gt_bboxes, mask_gt)
        tss = max(target_scores.sum(), 1.0)

        loss_cls = self.bce(cls_l, target_scores).sum() / tss
        loss_box = torch.zeros(())
        loss_dfl = torch.zeros(())
        loss_kpt = torch.zeros(())
        loss_kobj = torch.zeros(())
        if fg.any():
            weight = target_scores.sum(-1)[fg].unsqueeze(-1)
            tb = target_bboxes / stride  # grid units
            iou = box_iou_ciou(pred_bboxes[fg], tb[fg])
            loss_box = ((1.0 - iou).unsqueeze(-1) * weight).sum() / tss
            # DFL: cross-entropy to the two integer bins around each target distance
            anc = anchors.unsqueeze(0).expand(b, -1, -1)[fg]
            t = torch.cat((anc - tb[fg][:, :2], tb[fg][:, 2:] - anc), -1).clamp_(0, self.reg_max - 1 - 0.01)
            tl = t.long()
            tr = tl + 1
            wl = tr - t
            wr = 1 - wl
            logits = box_d[fg].view(-1, 4, self.reg_max)
            ce_l = F.cross_entropy(logits.reshape(-1, self.reg_max), tl.view(-1), reduction="none").view(-1, 4)
            ce_r = F.cross_entropy(logits.reshape(-1, self.reg_max), tr.view(-1), reduction="none").view(-1, 4)
            loss_dfl = ((ce_l * wl + ce_r * wr).mean(-1, keepdim=True) * weight).sum() / tss

            if self.nkpt:
                gt_k = gt[..., 5:].view(bs, -1, self.nkpt, 3)
                bi = torch.arange(bs).view(-1, 1).expand(-1, n)[fg]
                tk = gt_k[bi, gt_idx[fg]]  # [P, K, 3] pixels
                st = stride.unsqueeze(0).expand(b, -1, -1)[fg]  # [P, 1]
                raw = kpt_r[fg].view(-1, self.nkpt, 3)
                pxy = (raw[..., :2] * 2.0 + (anc[:, None, :] - 0.5)) * st[:, None, :]
                vis = (tk[..., 2] > 0).float()
                tbp = target_bboxes[fg]
                area = ((tbp[:, 2] - tbp[:, 0]) * (tbp[:, 3] - tbp[:, 1])).unsqueeze(-1)
                d = ((pxy - tk[..., :2]) ** 2).sum(-1)
                kfactor = (vis.numel() / (vis.sum() + 1e-9))
                e = d / (2 * self.sigmas[: self.nkpt]) ** 2 / (area + 1e-9) / 2
                loss_kpt = kfactor * ((1 - torch.exp(-e)) * vis).mean()
                loss_kobj = F.binary_cross_entropy_with_logits(raw[..., 2], vis)

        g = self.gains
        parts = dict(box=loss_box * g["box"], cls=loss_cls * g["cls"], dfl=loss_dfl * g["dfl"],
                     pose=loss_kpt * g["pose"], kobj=loss_kobj * g["kobj"])
        total = sum(parts.values()) * bs
        return total, {k: float(v) for k, v in parts.items()}

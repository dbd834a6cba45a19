#!/usr/bin/python3
"""The figure of docs/model.md "Blurred codes": on the hard bag flights of tools/bench_pipelines.sh
(run with PIPELINES including yolov8_agnostic and yolov8_agnostic_bitread), the corner errors of
the markers the soft-decision read adds (in the default pipeline's detections, not in the
soft_read: false one's) against those both report, per flight.

    /usr/bin/python3 plugins/detectors/yolov8/tools/plot_soft_read.py out/bench_pipelines docs/images/yolov8_soft_read_corners.png
"""
import csv, sys, numpy as np
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
def load(p):
    d={}
    for r in csv.DictReader(open(p)):
        d[(int(r["frame"]),int(r["id"]))]=np.array([float(r[k]) for k in ["x0","y0","x1","y1","x2","y2","x3","y3"]]).reshape(4,2)
    return d
R = sys.argv[1] + "/runs"
out = sys.argv[2]
fig,axes=plt.subplots(1,2,figsize=(10,3.6))
for ax, f, title in zip(axes,["hard_spiral_eight","hard_rect_eight"],["hard preset, spiral eight","hard preset, rect eight"]):
    soft=load(f"{R}/yolov8_agnostic/{f}_1/detections.csv"); bit=load(f"{R}/yolov8_agnostic_bitread/{f}_1/detections.csv"); gt=load(f"{R}/yolov8_agnostic/{f}_1/gt_markers.csv")
    err=lambda c,g: np.linalg.norm(c-g,axis=1).mean()
    both=[err(soft[k],gt[k]) for k in soft if k in bit and k in gt]
    new=[err(soft[k],gt[k]) for k in soft if k not in bit and k in gt]
    bins=np.linspace(0,2,41)
    ax.hist(both,bins=bins,density=True,alpha=0.55,label=f"read bit by bit or by libapriltag ({len(both)}), mean {np.mean(both):.2f} px")
    ax.hist(new,bins=bins,density=True,alpha=0.7,label=f"read only softly, corners fitted ({len(new)}), mean {np.mean(new):.2f} px")
    ax.set_xlabel("mean corner error against the truth, px"); ax.set_ylabel("density"); ax.set_title(title); ax.legend(fontsize=7)
fig.suptitle("Class-agnostic yolov8 on the hard bag flights: corners of the markers each read adds",fontsize=10)
fig.tight_layout(); fig.savefig(out,dpi=110)

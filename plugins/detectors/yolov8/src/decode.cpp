#include "decode.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "yolotag/common/box.hpp"

namespace yolotag::yolov8 {

Letterbox letterbox_params(int w0, int h0, int width, int height) {
  Letterbox lb;
  lb.width = width;
  lb.height = height;
  lb.scale = std::min(static_cast<double>(width) / w0, static_cast<double>(height) / h0);
  lb.inner_width = static_cast<int>(std::lround(w0 * lb.scale));
  lb.inner_height = static_cast<int>(std::lround(h0 * lb.scale));
  lb.left = (width - lb.inner_width) / 2;
  lb.top = (height - lb.inner_height) / 2;
  return lb;
}

cv::Mat letterbox(const cv::Mat& bgr, const Letterbox& lb, int pad_value) {
  cv::Mat out(lb.height, lb.width, CV_8UC3, cv::Scalar::all(pad_value));
  cv::Mat inner = out(cv::Rect(lb.left, lb.top, lb.inner_width, lb.inner_height));
  if (bgr.cols == lb.inner_width && bgr.rows == lb.inner_height) {
    bgr.copyTo(inner);
  } else {
    cv::resize(bgr, inner, inner.size(), 0, 0, lb.scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  return out;
}

cv::Mat input_blob(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  const int size[] = {1, 3, bgr.rows, bgr.cols};
  cv::Mat blob(4, size, CV_32F);
  std::vector<cv::Mat> channels;
  cv::split(bgr, channels);
  for (int c = 0; c < 3; ++c) {
    cv::Mat plane(bgr.rows, bgr.cols, CV_32F, blob.ptr<float>(0, c));
    channels[static_cast<std::size_t>(c)].convertTo(plane, CV_32F, 1.0 / 255.0);
  }
  return blob;
}

namespace {

inline float sigmoid(float x) { return 1.f / (1.f + std::exp(-x)); }

void check_shape(const cv::Mat& m, int channels, int h, int w, const std::string& what) {
  if (m.dims != 4 || m.size[0] != 1 || m.size[1] != channels || (h > 0 && m.size[2] != h) ||
      (w > 0 && m.size[3] != w) || m.type() != CV_32F) {
    std::string got = "[";
    for (int i = 0; i < m.dims; ++i) got += (i ? ", " : "") + std::to_string(m.size[i]);
    throw std::runtime_error(what + ": expected a float [1, " + std::to_string(channels) + ", H, W] tensor, got " +
                             got + "]");
  }
}

}  // namespace

std::vector<Candidate> decode_raw(const std::vector<cv::Mat>& outputs, const ModelSpec& spec, float conf) {
  const std::size_t per_level = spec.nkpt ? 3 : 2;
  if (outputs.size() != spec.strides.size() * per_level)
    throw std::runtime_error("raw layout: expected " + std::to_string(spec.strides.size() * per_level) +
                             " outputs, got " + std::to_string(outputs.size()));
  const int R = spec.reg_max;
  // Compare logits, not probabilities: sigmoid only for cells that pass.
  const float logit_conf = std::log(conf / (1.f - conf));
  std::vector<Candidate> out;
  std::vector<float> prob(static_cast<std::size_t>(R));
  for (std::size_t l = 0; l < spec.strides.size(); ++l) {
    const cv::Mat& box = outputs[l * per_level];
    const cv::Mat& cls = outputs[l * per_level + 1];
    check_shape(cls, spec.nc, -1, -1, "output cls" + std::to_string(spec.strides[l]));
    const int H = cls.size[2], W = cls.size[3], HW = H * W;
    check_shape(box, 4 * R, H, W, "output box" + std::to_string(spec.strides[l]));
    const cv::Mat* kpt = spec.nkpt ? &outputs[l * per_level + 2] : nullptr;
    if (kpt) check_shape(*kpt, 3 * spec.nkpt, H, W, "output kpt" + std::to_string(spec.strides[l]));
    const float stride = static_cast<float>(spec.strides[l]);
    const float* pc = cls.ptr<float>();
    const float* pb = box.ptr<float>();
    for (int cell = 0; cell < HW; ++cell) {
      int best = 0;
      float best_logit = pc[cell];
      for (int c = 1; c < spec.nc; ++c) {
        const float v = pc[static_cast<std::size_t>(c) * HW + cell];
        if (v > best_logit) best_logit = v, best = c;
      }
      if (best_logit <= logit_conf) continue;
      const int gy = cell / W, gx = cell % W;
      const float ax = gx + 0.5f, ay = gy + 0.5f;
      float dist[4];
      for (int side = 0; side < 4; ++side) {  // DFL: expectation of a softmax over R bins
        float mx = -1e30f;
        for (int r = 0; r < R; ++r) mx = std::max(mx, pb[static_cast<std::size_t>(side * R + r) * HW + cell]);
        float sum = 0.f, ex = 0.f;
        for (int r = 0; r < R; ++r) {
          const float e = std::exp(pb[static_cast<std::size_t>(side * R + r) * HW + cell] - mx);
          sum += e;
          ex += e * static_cast<float>(r);
        }
        dist[side] = ex / sum;
      }
      Candidate c;
      c.cls = best;
      c.score = sigmoid(best_logit);
      const float x1 = (ax - dist[0]) * stride, y1 = (ay - dist[1]) * stride;
      const float x2 = (ax + dist[2]) * stride, y2 = (ay + dist[3]) * stride;
      c.box = cv::Rect2f(x1, y1, x2 - x1, y2 - y1);
      if (kpt) {
        const float* pk = kpt->ptr<float>();
        c.has_kpts = true;
        for (int k = 0; k < 4; ++k) {
          const float kx = pk[static_cast<std::size_t>(3 * k) * HW + cell];
          const float ky = pk[static_cast<std::size_t>(3 * k + 1) * HW + cell];
          const float kv = pk[static_cast<std::size_t>(3 * k + 2) * HW + cell];
          c.kpts[static_cast<std::size_t>(k)] = cv::Point2f((kx * 2.f + gx) * stride, (ky * 2.f + gy) * stride);
          c.kvis[static_cast<std::size_t>(k)] = sigmoid(kv);
        }
      }
      out.push_back(c);
    }
  }
  return out;
}

std::vector<Candidate> decode_ultralytics(const cv::Mat& output, int nc, int nkpt, float conf) {
  const int C = 4 + nc + 3 * nkpt;
  if (output.type() != CV_32F || output.dims != 3 || output.size[0] != 1)
    throw std::runtime_error("ultralytics layout: expected a float [1, " + std::to_string(C) + ", N] tensor");
  // [1, C, N] (ultralytics' export) or [1, N, C] (some converters transpose it).
  const bool channels_first = output.size[1] == C;
  if (!channels_first && output.size[2] != C)
    throw std::runtime_error("ultralytics layout: neither dimension of [1, " + std::to_string(output.size[1]) + ", " +
                             std::to_string(output.size[2]) + "] is 4 + nc + 3K = " + std::to_string(C));
  const int N = channels_first ? output.size[2] : output.size[1];
  const float* p = output.ptr<float>();
  auto at = [&](int ch, int i) {
    return channels_first ? p[static_cast<std::size_t>(ch) * N + i] : p[static_cast<std::size_t>(i) * C + ch];
  };
  std::vector<Candidate> out;
  for (int i = 0; i < N; ++i) {
    int best = 0;
    float s = at(4, i);
    for (int c = 1; c < nc; ++c)
      if (at(4 + c, i) > s) s = at(4 + c, i), best = c;
    if (s <= conf) continue;
    Candidate c;
    c.cls = best;
    c.score = s;
    const float cx = at(0, i), cy = at(1, i), w = at(2, i), h = at(3, i);
    c.box = cv::Rect2f(cx - w / 2, cy - h / 2, w, h);
    if (nkpt == 4) {
      c.has_kpts = true;
      for (int k = 0; k < 4; ++k) {
        c.kpts[static_cast<std::size_t>(k)] = cv::Point2f(at(4 + nc + 3 * k, i), at(5 + nc + 3 * k, i));
        c.kvis[static_cast<std::size_t>(k)] = at(6 + nc + 3 * k, i);
      }
    }
    out.push_back(c);
  }
  return out;
}

namespace {
// A network with damaged weights can output NaN or infinity (found by fuzz_onnx: a NaN box reached
// the region decoder's float-to-int crop, undefined behaviour); such a candidate is no detection.
bool finite(const Candidate& x) {
  if (!std::isfinite(x.score) || !std::isfinite(x.box.x) || !std::isfinite(x.box.y) || !std::isfinite(x.box.width) ||
      !std::isfinite(x.box.height))
    return false;
  if (x.has_kpts)
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(x.kpts[k].x) || !std::isfinite(x.kpts[k].y) || !std::isfinite(x.kvis[k])) return false;
  return true;
}
}  // namespace

std::vector<Candidate> nms(std::vector<Candidate> c, float iou_threshold, bool class_aware, std::size_t max_det) {
  c.erase(std::remove_if(c.begin(), c.end(), [](const Candidate& x) { return !finite(x); }), c.end());
  std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<Candidate> kept;
  for (const Candidate& x : c) {
    bool suppressed = false;
    for (const Candidate& k : kept)
      if ((!class_aware || k.cls == x.cls) && common::iou(k.box, x.box) > iou_threshold) {
        suppressed = true;
        break;
      }
    if (!suppressed) kept.push_back(x);
    if (kept.size() >= max_det) break;
  }
  return kept;
}

void to_image(Candidate* c, const Letterbox& lb) {
  const float s = static_cast<float>(1.0 / lb.scale);
  // The network works in pixel-edge coordinates (the training labels are normalised from the
  // image's outer edge); OpenCV's convention puts pixel centres at integers: hence the -0.5.
  auto tf = [&](cv::Point2f p) { return cv::Point2f((p.x - lb.left) * s - 0.5f, (p.y - lb.top) * s - 0.5f); };
  const cv::Point2f tl = tf(c->box.tl()), br = tf(c->box.br());
  c->box = cv::Rect2f(tl, br);
  for (auto& k : c->kpts) k = tf(k);
}

}  // namespace yolotag::yolov8

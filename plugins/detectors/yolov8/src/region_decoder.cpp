#include "region_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
}

namespace yolotag::yolov8 {

namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};
const FamilyEntry kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
};

double overlap(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace

struct RegionDecoder::Impl {
  const FamilyEntry* entry = nullptr;
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  double min_margin = 0.0;
  ~Impl() {
    if (detector) apriltag_detector_destroy(detector);
    if (family) entry->destroy(family);
  }
};

const std::vector<std::string>& RegionDecoder::families() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& f : kFamilies) v.emplace_back(f.name);
    return v;
  }();
  return names;
}

RegionDecoder::RegionDecoder(const std::string& family, int max_hamming, double min_decision_margin)
    : impl_(std::make_unique<Impl>()) {
  for (const auto& f : kFamilies)
    if (family == f.name) impl_->entry = &f;
  if (!impl_->entry) throw std::invalid_argument("tag family '" + family + "' is not one libapriltag ships");
  impl_->family = impl_->entry->create();
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, max_hamming);
  // The crop is already at (or above) full resolution and small: no decimation, one thread.
  impl_->detector->quad_decimate = 1.0f;
  impl_->detector->quad_sigma = 0.0f;
  impl_->detector->refine_edges = true;
  impl_->detector->decode_sharpening = 0.25;
  impl_->detector->nthreads = 1;
  impl_->min_margin = min_decision_margin;
}

RegionDecoder::~RegionDecoder() = default;

std::optional<DecodedMarker> RegionDecoder::decode(const cv::Mat& grey, const cv::Rect2d& box, double margin,
                                                   double min_side_px) const {
  CV_Assert(grey.type() == CV_8UC1);
  const double grow = std::max(4.0, margin * std::max(box.width, box.height));
  const cv::Rect2d want(box.x - grow, box.y - grow, box.width + 2 * grow, box.height + 2 * grow);
  const cv::Rect crop = cv::Rect(cv::Point(static_cast<int>(std::floor(want.x)), static_cast<int>(std::floor(want.y))),
                                 cv::Point(static_cast<int>(std::ceil(want.br().x)), static_cast<int>(std::ceil(want.br().y)))) &
                        cv::Rect(0, 0, grey.cols, grey.rows);
  if (crop.width < 8 || crop.height < 8) return std::nullopt;
  const double side = std::max(1.0, std::min(box.width, box.height));
  const double up = std::clamp(min_side_px / side, 1.0, 4.0);
  cv::Mat patch;
  if (up > 1.0) {
    cv::resize(grey(crop), patch, cv::Size(), up, up, cv::INTER_CUBIC);
  } else {
    patch = grey(crop).clone();
  }
  image_u8_t im{patch.cols, patch.rows, static_cast<int32_t>(patch.step), patch.data};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &im);
  std::optional<DecodedMarker> best;
  double best_overlap = 0.05;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det;
    zarray_get(found, i, &det);
    if (det->decision_margin < impl_->min_margin) continue;
    DecodedMarker m;
    m.id = det->id;
    m.hamming = det->hamming;
    m.decision_margin = det->decision_margin;
    // libapriltag: p[0..3] = bottom-left, bottom-right, top-right, top-left of the upright tag,
    // pixel centres at +0.5. Framework: TL, TR, BR, BL, centres at integers. In the upscaled
    // patch a pixel-edge coordinate u maps back to u / up in the crop.
    static constexpr int kLib[4] = {3, 2, 1, 0};
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (int k = 0; k < 4; ++k) {
      const double u = det->p[kLib[k]][0], v = det->p[kLib[k]][1];  // edge coordinates of the patch
      m.corners[static_cast<std::size_t>(k)] = cv::Point2d(crop.x + u / up - 0.5, crop.y + v / up - 0.5);
      x0 = std::min(x0, m.corners[k].x), x1 = std::max(x1, m.corners[k].x);
      y0 = std::min(y0, m.corners[k].y), y1 = std::max(y1, m.corners[k].y);
    }
    const double ov = overlap(cv::Rect2d(x0, y0, x1 - x0, y1 - y0), box);
    if (ov > best_overlap) best_overlap = ov, best = m;
  }
  apriltag_detections_destroy(found);
  return best;
}

}  // namespace yolotag::yolov8

// The `apriltag` detector: libapriltag 3.3 on the frame's grey image, every decoded marker of
// the configured family reported with corners in the framework's order and pixel convention.
// With `track: true` it searches only the crops where the runtime's prediction says the map's
// markers must be (full resolution), and the whole frame where no prediction is good.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/corner_convention.hpp"
#include "yolotag/apriltag/families.hpp"
#include "yolotag/detector.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/plugin.hpp"
#include "region_search.hpp"

namespace yolotag::apriltag {
namespace {

struct DetectorDeleter {
  void operator()(apriltag_detector_t* d) const { apriltag_detector_destroy(d); }
};
struct DetectionsDeleter {
  void operator()(zarray_t* z) const { apriltag_detections_destroy(z); }
};

class AprilTagDetector final : public Detector {
 public:
  // The smallest side (full and decimated image) handed to libapriltag; measured over sides of
  // 1..40 px and decimate 1, 1.5, 2, 3.5, 8: it crashed up to a decimated side of 3.3 px, never
  // from 4 px on.
  static constexpr int kMinSidePx = 4;

  static ParamSchema schema() {
    ParamSchema s;
    s.add_enum("family", family_names(), "tag36h11").describe("tag family (libapriltag's name)");
    s.add_double("decimate", 2.0)
        .range(1.0, 8.0)
        .describe("quad detection on an image decimated by this factor (faster; corners are "
                  "still refined on the full image when refine_edges is on)");
    s.add_double("sigma", 0.0)
        .range(0.0, 10.0)
        .describe("Gaussian blur (pixels) before quad detection; helps noisy images");
    s.add_bool("refine_edges", true).describe("snap quad edges to strong gradients on the full image");
    s.add_int("threads", 1).range(1, 64).describe("worker threads of libapriltag");
    s.add_double("decode_sharpening", 0.25)
        .range(0.0, 10.0)
        .describe("sharpening of the sampled bit values; helps small tags");
    s.add_int("max_hamming", 2)
        .range(0, 3)
        .describe("bit errors corrected when decoding (3 costs much memory for large families)");
    s.add_double("min_margin", 0.0)
        .range(0.0, 255.0)
        .describe("drop detections whose decision margin (grey levels) is below this");
    s.add_bool("track", false)
        .describe("map-guided tracking: search only the regions where the map's markers must appear "
                  "(predicted from the previous poses; needs camera:, map: and a solver), at full "
                  "resolution; the whole frame (at `decimate`) where no prediction is good");
    s.add_bool("track_full_on_miss", true)
        .describe("track: when a marker predicted wholly in view is not found in its region, "
                  "search the whole frame too");
    return s;
  }

  void configure(const Params& params, const StageContext& context) override {
    stage_ = context.stage.empty() ? "detector" : context.stage;
    track_ = params.get_bool("track");
    full_on_miss_ = params.get_bool("track_full_on_miss");
    if (track_ && (!context.camera || !context.map))
      throw ConfigError("track", "is true, which needs the pipeline's 'camera:' and 'map:' (the prediction "
                                 "projects the map's markers into the image)");
    family_name_ = params.get_string("family");
    family_ = create_family(family_name_);
    // The region's quiet zone (PredictionOptions::quiet_zone) is sized for tag36h11's code;
    // tagStandard41h12's reaches 0.275 of the square further (its outer data ring).
    region_reach_ = code_reach_beyond_tag36h11(family_name_);
    detector_.reset(apriltag_detector_create());
    max_hamming_ = static_cast<int>(params.get_int("max_hamming"));
    apriltag_detector_add_family_bits(detector_.get(), family_.get(), max_hamming_);
    detector_->quad_decimate = static_cast<float>(params.get_double("decimate"));
    detector_->quad_sigma = static_cast<float>(params.get_double("sigma"));
    detector_->refine_edges = params.get_bool("refine_edges");
    detector_->nthreads = static_cast<int>(params.get_int("threads"));
    detector_->decode_sharpening = params.get_double("decode_sharpening");
    min_margin_ = params.get_double("min_margin");
    decimate_ = detector_->quad_decimate;
  }

  bool wants_prediction() const override { return track_; }

  std::vector<Detection> detect(const Frame& frame) override { return search(gray_of(frame), cv::Point(0, 0), decimate_); }

  std::vector<Detection> detect_with_prediction(const Frame& frame, const MarkerPrediction& prediction) override {
    const cv::Mat& gray = gray_of(frame);
    if (!track_) return search(gray, cv::Point(0, 0), decimate_);
    if (prediction.full_search || prediction.markers.empty()) {
      ++counts_.full;
      return search(gray, cv::Point(0, 0), decimate_);
    }
    // Each crop at full resolution; a decode counts only where the prediction expects it.
    std::map<int, Detection> found;
    for (const cv::Rect& r : search_regions(prediction, region_reach_, gray.size())) {
      for (Detection& d : search(gray(r), r.tl(), 1.0)) {
        if (!agrees_with_prediction(d.id, d.corners, prediction)) {
          ++counts_.dropped;
          continue;
        }
        auto it = found.find(d.id);
        if (it == found.end() || it->second.confidence < d.confidence) found[d.id] = std::move(d);
      }
    }
    if (full_on_miss_) {
      for (const auto& m : prediction.markers) {
        // A marker at the border may be cut by it: libapriltag cannot decode it anywhere.
        if (m.in_view && found.count(m.id) == 0) {
          ++counts_.after_miss;
          return search(gray, cv::Point(0, 0), decimate_);
        }
      }
    }
    ++counts_.tracked;
    std::vector<Detection> out;
    for (auto& [id, d] : found) out.push_back(std::move(d));
    return out;
  }

 private:
  // Runs libapriltag on `gray` (the frame, or a crop of it whose top-left is `origin` in the
  // frame) with quad detection decimated by `decimate`; corners in frame pixels.
  std::vector<Detection> search(const cv::Mat& gray, cv::Point origin, double decimate) {
    detector_->quad_decimate = static_cast<float>(decimate);
    // libapriltag reads out of bounds (and segfaults) when the image it thresholds, the one
    // decimated by quad_decimate, has a side of a few pixels; no marker fits in so few.
    const double decimated_side = std::min(gray.cols, gray.rows) / std::max(1.0, decimate);
    if (std::min(gray.cols, gray.rows) < kMinSidePx || decimated_side < kMinSidePx) return {};
    // libapriltag reads rows with a stride, so a cv::Mat (even a view) can be used in place.
    image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]), const_cast<uint8_t*>(gray.ptr<uint8_t>(0))};
    std::unique_ptr<zarray_t, DetectionsDeleter> found(apriltag_detector_detect(detector_.get(), &im));

    std::vector<Detection> out;
    out.reserve(static_cast<std::size_t>(zarray_size(found.get())));
    for (int i = 0; i < zarray_size(found.get()); ++i) {
      apriltag_detection_t* det = nullptr;
      zarray_get(found.get(), i, &det);
      if (det->decision_margin < min_margin_) continue;
      Detection d;
      d.id = det->id;
      // Decision margin (grey levels between the bit values and the threshold) mapped to
      // [0, 1): 50 grey levels -> 0.5; each corrected bit error halves it.
      const double margin = std::max(0.0, static_cast<double>(det->decision_margin));
      d.confidence = margin / (margin + 50.0) / std::pow(2.0, det->hamming);
      d.corners = framework_corners(*det, 1.0, cv::Point2d(origin.x, origin.y));
      double x0 = d.corners[0].x, x1 = x0, y0 = d.corners[0].y, y1 = y0;
      for (const auto& c : d.corners) {
        x0 = std::min(x0, c.x); x1 = std::max(x1, c.x);
        y0 = std::min(y0, c.y); y1 = std::max(y1, c.y);
      }
      d.box = cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
      d.detector = "apriltag";
      out.push_back(std::move(d));
    }
    return out;
  }

  const cv::Mat& gray_of(const Frame& frame) {
    if (frame.image.empty()) throw StageError(stage_, "frame " + std::to_string(frame.seq) + " has no image");
    const cv::Mat* gray = &frame.image;
    if (frame.image.type() == CV_8UC3) {
      cv::cvtColor(frame.image, gray_, cv::COLOR_BGR2GRAY);
      gray = &gray_;
    } else if (frame.image.type() == CV_8UC4) {
      cv::cvtColor(frame.image, gray_, cv::COLOR_BGRA2GRAY);
      gray = &gray_;
    } else if (frame.image.type() != CV_8UC1) {
      throw StageError(stage_, "frame " + std::to_string(frame.seq) +
                                   ": image type must be 8-bit grey or BGR, got type " +
                                   std::to_string(frame.image.type()));
    }
    return *gray;
  }

 public:
  void close() override {
    if (track_ && detector_) {
      std::cerr << stage_ << " (apriltag): tracking: " << counts_.tracked << " frames searched in the predicted regions, "
                << counts_.full << " whole (no good prediction), " << counts_.after_miss
                << " whole after a predicted marker was missed; " << counts_.dropped
                << " decodes dropped (disagreeing with the prediction)\n";
    }
    // The detector holds a pointer to the family: destroy it first.
    detector_.reset();
    family_.reset();
  }

  ~AprilTagDetector() override { close(); }

 private:
  std::string stage_ = "detector";
  std::string family_name_;
  double region_reach_ = 0.0;  // track: how much further than the predicted regions the code reaches
  // Declared before detector_ so that it is destroyed after it.
  FamilyPtr family_;
  std::unique_ptr<apriltag_detector_t, DetectorDeleter> detector_;
  int max_hamming_ = 2;
  double decimate_ = 2.0;
  bool track_ = false, full_on_miss_ = true;
  struct {
    std::uint64_t tracked = 0, full = 0, after_miss = 0, dropped = 0;
  } counts_;
  double min_margin_ = 0.0;
  cv::Mat gray_;
};

}  // namespace
}  // namespace yolotag::apriltag

YOLOTAG_PLUGIN(yolotag::apriltag::AprilTagDetector, "apriltag", yolotag::PluginKind::kDetector, "1.0.0",
               "AprilTag markers with libapriltag 3.3 (any of its families); map-guided tracking",
               yolotag::kUsesPrediction)

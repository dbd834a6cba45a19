#include "region_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "corner_refine.hpp"
#include "yolotag/common/box.hpp"

namespace yolotag::yolov8 {

namespace {

Detection detection_of(int id, const std::array<cv::Point2d, 4>& corners) {
  Detection d;
  d.id = id;
  d.corners = corners;
  d.box = common::box_of(corners);
  d.detector = "yolov8";
  // A code verified where the map says this marker is: as certain as a decode gets.
  d.confidence = 1.0;
  return d;
}

// A marker predicted at the border can be whole in the image only when no predicted corner lies
// further outside it than the prediction's uncertainty.
bool could_be_whole(const PredictedMarker& m, int width, int height) {
  for (const cv::Point2d& c : m.corners) {
    const double outside = std::max({-c.x, -c.y, c.x - (width - 1), c.y - (height - 1)});
    if (outside > m.radius_px) return false;
  }
  return true;
}

}  // namespace

RegionResult RegionTracker::confirm(const cv::Mat& grey, const MarkerPrediction& prediction) const {
  CV_Assert(grey.type() == CV_8UC1);
  RegionResult out;
  for (const PredictedMarker& m : prediction.markers) {
    // A marker predicted at the border (entering or leaving the view) may be cut by it: the
    // code is not read through its predicted corners, but libapriltag in its clipped region
    // finds it where it is whole after all, as the whole-frame path's decode does. Not finding
    // it there is no miss: its entering the view is the schedule's business.
    if (!m.in_view && !could_be_whole(m, grey.cols, grey.rows)) continue;
    bool confirmed = false, disagreed = false;
    // 1. The code read through the predicted corners, refined on the edges: finds the marker
    //    cheaply while the prediction is within the refinement's reach. Its corners are then
    //    libapriltag's in a tight crop around it (the crop the whole-frame path decodes too, so
    //    the corners are the same); where libapriltag decodes nothing there, the refined ones.
    if (reader_ != nullptr && m.in_view) {
      std::array<cv::Point2d, 4> c = m.corners;
      if (options_.refine) refine_corners(grey, &c);
      const apriltag::CodeReading r = reader_->read(grey, c);
      if (r.ok) {
        // The corners come in the predicted marker's own order: a code read under a quarter
        // turn is another marker (or this one where the prediction is wrong), not this one.
        if (r.id == m.id && r.rotation == 0 && agrees_with_prediction(r.id, c, prediction)) {
          std::optional<DecodedMarker> d;
          if (decoder_ != nullptr)
            d = decoder_->decode(grey, common::box_of(c), options_.decode_margin, options_.decode_min_side);
          if (d && d->id != m.id) {
            disagreed = true;
          } else {
            out.confirmed.push_back(detection_of(m.id, d ? d->corners : c));
            ++out.by_code;
            confirmed = true;
          }
        } else {
          disagreed = true;
        }
      }
    }
    // 2. libapriltag in the region around the predicted marker.
    if (!confirmed && !disagreed && decoder_ != nullptr && m.region.area() > 0) {
      const cv::Rect2d box = common::box_of(m.corners) & cv::Rect2d(0, 0, grey.cols, grey.rows);
      const double side = std::max(1.0, std::max(box.width, box.height));
      if (box.area() > 0) {
        const double reach = options_.search_px > 0 ? std::min(m.radius_px, options_.search_px) : m.radius_px;
        if (auto d = decoder_->decode(grey, box, options_.decode_margin + reach / side, options_.decode_min_side)) {
          if (d->id == m.id && agrees_with_prediction(d->id, d->corners, prediction)) {
            out.confirmed.push_back(detection_of(m.id, d->corners));
            ++out.by_apriltag;
            confirmed = true;
          } else {
            disagreed = true;
          }
        }
      }
    }
    if (disagreed) ++out.dropped;
    if (!confirmed && m.in_view) out.missed.push_back(m.id);
  }
  return out;
}

TrackSchedule::Reason TrackSchedule::before_regions(const MarkerPrediction& prediction) const {
  if (prediction.full_search || prediction.markers.empty() || !ran_once_) return Reason::kNoPrediction;
  if (since_network_ + 1 >= full_every_) return Reason::kPeriodic;
  // After a frame without a usable prediction (searched whole) nothing is known of what was
  // predicted then; a marker wholly in view and missed is the miss rule's.
  if (known_valid_)
    for (const PredictedMarker& m : prediction.markers)
      if (known_.count(m.id) == 0) return Reason::kEntering;
  return Reason::kTrack;
}

TrackSchedule::Reason TrackSchedule::after_regions(const MarkerPrediction&, const RegionResult& result) const {
  // Nothing confirmed: no pose from this frame without the network.
  if (result.confirmed.empty() && !result.missed.empty()) return Reason::kMiss;
  for (int id : result.missed)
    if (unfound_.count(id) == 0) return Reason::kMiss;
  return Reason::kTrack;
}

void TrackSchedule::network_ran(const MarkerPrediction& prediction, const std::vector<Detection>& found) {
  since_network_ = 0;
  ran_once_ = true;
  std::set<int> found_ids;
  for (const Detection& d : found) found_ids.insert(d.id);
  known_ = found_ids;
  known_valid_ = !prediction.full_search && !prediction.markers.empty();
  unfound_.clear();
  for (const PredictedMarker& m : prediction.markers) {
    known_.insert(m.id);
    if (m.in_view && found_ids.count(m.id) == 0) unfound_.insert(m.id);
  }
}

void TrackSchedule::tracked(const MarkerPrediction& prediction, const RegionResult& result) {
  ++since_network_;
  known_.clear();
  known_valid_ = true;
  for (const PredictedMarker& m : prediction.markers) known_.insert(m.id);
  // A marker found again leaves the unfound ones: its next miss calls the network again.
  for (const Detection& d : result.confirmed) unfound_.erase(d.id);
}

}  // namespace yolotag::yolov8

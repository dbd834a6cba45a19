#pragma once
// The yolov8 detector's tracking mode (track: true), frame by frame: in a frame the network
// does not run on, each marker the runtime predicts wholly in view is confirmed in its predicted
// region by the hybrid's decoder alone, without the network (one at the border is skipped: cut
// by the edge, it reads no code):
//   1. the predicted corners refined on the image's edges and the code read through them
//      (apriltag::CodeReader: a few hundred samples, the cheap path while the prediction is
//      within the refinement's reach);
//   2. where that reads no code: libapriltag on a crop around the predicted marker, grown by
//      the prediction's uncertainty (RegionDecoder, the hybrid's full-resolution decoder).
// A marker no code confirms is missed: the network's class (the lab model's fallback for
// markers no code reads on: blur, noise) is used where the miss makes the network run.
// A code that reads another id than the predicted one (or the predicted id turned by a quarter,
// or corners outside the marker's region) is dropped, never relabelled: the SDK's rule,
// yolotag::agrees_with_prediction. Which frames the network does run on is TrackSchedule's.

#include <map>
#include <set>
#include <vector>

#include <opencv2/core.hpp>

#include "region_decoder.hpp"
#include "yolotag/apriltag/code_reader.hpp"
#include "yolotag/detection.hpp"
#include "yolotag/marker_prediction.hpp"

namespace yolotag::yolov8 {

struct RegionResult {
  std::vector<Detection> confirmed;  // decoded in their predicted regions, one per predicted id
  std::vector<int> missed;           // predicted wholly in view (in_view) and not confirmed
  int dropped = 0;                   // decodes that disagreed with the prediction
  int by_code = 0, by_apriltag = 0;  // how the confirmed ones were confirmed
};

struct RegionTrackerOptions {
  double decode_margin = 0.3;  // the crop: the predicted box grown by this fraction per side ...
  // ... and by the prediction's radius, at most this many pixels (0: the whole radius). The
  // SDK's radius is a 3-sigma bound for unknown motion (tens of pixels); a marker beyond a
  // smaller reach is missed here and found by the network the miss calls.
  double search_px = 10.0;
  // Small markers' crops upscaled to this side before libapriltag (the whole-frame path's
  // decode_min_side); 0: never, the crop at full resolution.
  double decode_min_side = 0.0;
  bool refine = true;          // refine the predicted corners before reading the code
};

class RegionTracker {
 public:
  // Either may be null (then that path is skipped); both are owned by the detector.
  RegionTracker(const RegionDecoder* decoder, const apriltag::CodeReader* reader, RegionTrackerOptions options)
      : decoder_(decoder), reader_(reader), options_(options) {}

  // `grey`: the full CV_8UC1 frame.
  RegionResult confirm(const cv::Mat& grey, const MarkerPrediction& prediction) const;

 private:
  const RegionDecoder* decoder_;
  const apriltag::CodeReader* reader_;
  RegionTrackerOptions options_;
};

// When the network runs on the whole frame in tracking mode. Before any region work: where no
// prediction is good (start, loss: the SDK's full_search), every `full_every` frames, and when
// a marker enters the prediction (predicted now, neither predicted nor found in the frame
// before, which had a usable prediction: entering the view). After the regions: when a marker predicted wholly in view was
// not confirmed, unless the last whole-frame search did not find it either (then its misses
// wait for the next periodic whole frame, so a marker hidden for long costs one network run
// per full_every frames, not one per frame); and when nothing at all is confirmed.
class TrackSchedule {
 public:
  enum class Reason { kTrack, kNoPrediction, kPeriodic, kEntering, kMiss };

  explicit TrackSchedule(int full_every) : full_every_(full_every) {}

  // Before the regions: kTrack, or why the network runs on this frame.
  Reason before_regions(const MarkerPrediction& prediction) const;
  // After the regions: kTrack, or kMiss.
  Reason after_regions(const MarkerPrediction& prediction, const RegionResult& result) const;

  // What happened on the frame: the network ran on it (with what it found) or only the regions.
  void network_ran(const MarkerPrediction& prediction, const std::vector<Detection>& found);
  void tracked(const MarkerPrediction& prediction, const RegionResult& result);

 private:
  int full_every_;
  int since_network_ = 0;          // frames since the network last ran (0: on the frame before)
  bool ran_once_ = false;
  std::set<int> known_;            // ids predicted or found in the frame before
  bool known_valid_ = false;       // the frame before had a usable prediction
  std::set<int> unfound_;          // predicted in view, but the last whole-frame search missed them
};

}  // namespace yolotag::yolov8

// The `yolov8` detector: a YOLOv8 ONNX model run through OpenCV DNN on the CPU finds the
// markers at reduced resolution (letterboxed input); optionally each found marker's code is
// then read at full resolution in its region (libapriltag on a crop: the hybrid design), which
// gives the id and precise corners where it decodes. Where it does not: a model whose classes
// are ids (the lab model) keeps the network's class and keypoints; a class-agnostic model (one
// class per family, or one class for all its families) reads the code through the homography of
// the network's corners (against the map's ids too, with more bit errors, when the pipeline's map
// is of the family) and keeps the marker only when a code matches; its id never comes from the
// class.
// With `track: true` (map-guided tracking) the network runs on the whole frame only every
// `full_every` frames or where the prediction is not enough (src/region_tracker.hpp); in the
// frames between, the markers the runtime predicts are confirmed by decoding in their regions.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "corner_refine.hpp"
#include "decode.hpp"
#include "model_spec.hpp"
#include "onnx_check.hpp"
#include "region_decoder.hpp"
#include "region_decoder_pool.hpp"
#include "region_tracker.hpp"
#include "blurred_marker.hpp"
#include "template_fit.hpp"
#include "yolotag/apriltag/blurred_code_reader.hpp"
#include "yolotag/apriltag/code_reader.hpp"
#include "yolotag/apriltag/families.hpp"
#include "yolotag/apriltag/tag_image.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/detector.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/plugin.hpp"

namespace {

using namespace yolotag;
namespace yv = yolotag::yolov8;

// A softly read marker's fitted corners replace its edges' when the fitted blur's sigma is at
// least this many cells: then +-2 sigma of each edge's step reaches the cells beside it.
constexpr double kFitMinBlurCells = 0.25;

class Yolov8Detector final : public Detector {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add("model", ParamType::kPath).optional().existing().describe(
        "ONNX model: our raw-head export (train/export.py, with its sidecar MODEL.yaml) or an ultralytics "
        "detect/pose export (default: the shipped model, models/" YOLOV8_SHIPPED_MODEL_NAME ")");
    s.add("metadata", ParamType::kPath).optional().existing().describe(
        "sidecar YAML of the model (default: MODEL.yaml beside MODEL.onnx when it exists)");
    s.add_enum("layout", {"auto", "raw", "detect", "pose"}, "auto")
        .describe("output layout: raw (per-level head outputs, decoded here), detect ([1, 4+nc, N]), pose "
                  "([1, 4+nc+12, N]); auto: the sidecar's, else from the output count and shape");
    s.add("input_size", ParamType::kIntList).optional().size(2).range(32, 4096).describe(
        "network input [width, height], multiples of 32 (default: the sidecar's)");
    s.add("confidence", ParamType::kDouble).optional().range(0.001, 0.999).describe(
        "minimum class score of a detection (default: the model's operating threshold from its sidecar: the "
        "family's family_conf, else conf, else 0.5)");
    s.add_double("nms_iou", 0.5).range(0.05, 0.95).describe("class-aware NMS: IoU above which the weaker box goes");
    s.add_double("duplicate_iou", 0.6).range(0.05, 1.0).describe(
        "after decoding, one detection per marker: of two boxes overlapping by more than this IoU (any class) "
        "the decoded, else the stronger, stays (1 = off)");
    s.add_int("max_detections", 64).range(1, 1000).describe("at most this many detections per frame");
    s.add("ids", ParamType::kIntList).optional().describe(
        "marker id of each class index (default: the sidecar's ids, else class index + id_offset)");
    s.add_int("id_offset", 0).describe("id = class index + this, when neither ids nor the sidecar give ids");
    s.add_enum("corners", {"auto", "keypoints", "box"}, "auto")
        .describe("where the corners come from when a marker is not decoded: the model's keypoints, or the "
                  "box's corners (the paper's prototype); auto: keypoints when the model has them");
    s.add_bool("refine", true).describe(
        "refine undecoded markers' corners at full resolution (edges of the black square, sub-pixel)");
    s.add_bool("decode", true).describe(
        "read each marker's code at full resolution in its region (libapriltag on a crop): id and corners "
        "from the code where it decodes");
    ParamSpec& family = s.add("family", ParamType::kEnum);
    family.choices = yv::RegionDecoder::families();
    family.optional().describe(
        "tag family of the markers (default: the sidecar's family; a class-agnostic model keeps only the "
        "detections of its class for this family)");
    s.add("decode_margin", ParamType::kDouble).optional().range(0, 2).describe(
        "the crop is the box grown by this fraction per side (default: the family's, RegionDecoder::default_margin: "
        "tag36h11 0.3, grown by how much further the family's code reaches past its corners; tagStandard41h12 "
        "0.575, whose data ring lies outside its square)");
    s.add_double("decode_min_side", 40.0).range(8, 400).describe(
        "crops of markers smaller than this (px) are upscaled to it before decoding");
    s.add_int("decode_max_hamming", 1).range(0, 3).describe("bit errors accepted by the decoder");
    s.add_double("edge_margin_px", 10.0).range(0, 100).describe(
        "markers the network finds but nobody decodes are dropped when their box comes this close to the image "
        "border: cut by the edge, their corners are guesses (0 keeps them); a class-agnostic model's are kept where "
        "each edge's visible part places its line (corners outside the image measured) and the code reads");
    s.add("fallback_confidence", ParamType::kDouble).optional().range(0, 1).describe(
        "an undecoded marker is kept (with the network's class; a class-agnostic model's: when its code reads "
        "through the corners) when its score is at least this (1 = decoded markers only; default: confidence)");
    s.add_bool("keep_unknown_ids", false).describe(
        "keep decoded markers whose id is none of the model's classes (default: drop them; a class-agnostic "
        "model keeps every id of its family, and the solver uses those of the map)");
    s.add_bool("read_code", true).describe(
        "class-agnostic model: where libapriltag decodes nothing, read the code through the homography of the "
        "network's (refined) corners and match it against the family's code book");
    s.add("code_max_hamming", ParamType::kInt).optional().range(0, 3).describe(
        "bit errors accepted when reading the code through the network's corners (default: the family's, "
        "CodeReader::default_max_hamming: 2, tag16h5 1, whose 30 short codes a random pattern would match "
        "within 2 bits 25 % of the time)");
    s.add_bool("soft_read", true).describe(
        "class-agnostic model: where the code does not read bit by bit through measured (refined) corners, read "
        "it by soft decision (each bit weighed by how clearly it lies on its side of the threshold; "
        "CodeReader::read_soft) within soft_max_distance and soft_min_gap, then fit the marker's corners to its "
        "whole blurred image (kept only where that fit holds). Reads blurred markers the bit read rejects");
    s.add("soft_max_distance", ParamType::kDouble).optional().range(0, 16).describe(
        "soft_read: the nearest code's soft distance at most this (default: the family's, CodeReader::"
        "default_soft_limits, chosen on validation: tag36h11 2.5, tag25h9 1, tagStandard41h12 2.5; tag16h5 has "
        "none and never soft-reads unless both limits are given)");
    s.add("soft_min_gap", ParamType::kDouble).optional().range(0, 16).describe(
        "soft_read: every other code (and rotation) at least this much further (default: the family's: "
        "tag36h11 2, tag25h9 2, tagStandard41h12 1.5)");
    s.add_bool("blurred_read", false).describe(
        "class-agnostic model: where no read above holds, read the code by maximum likelihood over the family's "
        "code book (BlurredCodeReader: the marker's whole image modelled for each code, blurred, under the "
        "lighting that fits it best; accepted within blurred_min_log_ratio and blurred_min_explained, and only "
        "where no quad a cell over and no other family of the model explains the pixels better), through the "
        "measured corners, the wide search's or the network's; the corners are then fitted to the blurred image "
        "and the marker kept only where the code reads again through them. Reads markers blurred across their "
        "cells that sampling each cell cannot");
    s.add("blurred_min_score", ParamType::kDouble).optional().range(0, 1).describe(
        "blurred_read: only candidates the network scores at least this (default: the model's pooled operating "
        "threshold, its sidecar's conf, 0.2 for the shipped model; the read costs 10-20 ms a candidate, and the "
        "family thresholds below it admit many candidates that are no marker of the family)");
    s.add("blurred_min_log_ratio", ParamType::kDouble).optional().range(0, 1e6).describe(
        "blurred_read: 0.5 * pixels * ln(next nearest code's residual / the nearest's) at least this (default: the "
        "family's, BlurredCodeReader::default_limits, chosen on validation: tag36h11 120, tag25h9 15, "
        "tagStandard41h12 80, tag16h5 15)");
    s.add("blurred_min_explained", ParamType::kDouble).optional().range(0, 1).describe(
        "blurred_read: the share of the pixels' variance the nearest code explains at least this (default: the "
        "family's: tag36h11 0.8, tag25h9 0.85, tagStandard41h12 0.8, tag16h5 0.8)");
    s.add_bool("read_map_codes", false).describe(
        "class-agnostic model in a pipeline with a map of the configured family: a code that matches none of "
        "the family's codes is read again against the map's ids only, bit by bit with up to "
        "map_code_max_hamming errors, then by soft decision (map_soft_max_distance, map_soft_min_gap), also "
        "through the network's corners; the marker's corners are then fitted to its blurred image and it is "
        "dropped where that fit does not hold. Ids outside the map still come from the whole family");
    s.add("map_code_max_hamming", ParamType::kInt).optional().range(0, 16).describe(
        "bit errors accepted when reading against the map's ids (default: CodeReader::"
        "default_max_hamming_among: never two of the map's codes within reach, random bits matching one at "
        "most 5 % of the time; 8 ids of tag36h11: 5 or more)");
    s.add_double("map_soft_max_distance", 6.0).range(0, 64).describe(
        "read_map_codes: where neither bit-by-bit read holds, the soft-decision read against the map's ids "
        "accepts the nearest within this soft distance (default chosen on validation, docs/model.md; tag36h11 "
        "with the lab's eight ids)");
    s.add_double("map_soft_min_gap", 2.0).range(0, 64).describe(
        "read_map_codes: every other of the map's codes (and rotation) at least this much further");
    s.add_int("threads", 2).range(1, 64).describe(
        "OpenCV threads: the network's inference, then its candidates' decodes, refinements and code reads side by "
        "side (the same detections as one thread); process-wide in OpenCV");
    s.add_bool("track", false).describe(
        "map-guided tracking: the network on the whole frame only every full_every frames, where no prediction "
        "is good, when a marker enters the view or a predicted one is not confirmed; in between, the predicted "
        "markers confirmed by decoding in their regions (needs camera:, map: and a solver)");
    s.add_int("full_every", 10).range(1, 100000).describe(
        "track: the network runs on the whole frame at least every this many frames (1: every frame)");
    s.add_double("track_search_px", 10.0).range(0, 1000).describe(
        "track: where the code does not read through the predicted corners, libapriltag searches the predicted "
        "box grown by decode_margin and by the prediction's uncertainty, at most this many pixels (0: all of it)");
    s.add_double("track_min_side", 0.0).range(0, 400).describe(
        "track: crops of markers smaller than this (px) are upscaled to it before libapriltag (0: never)");
    return s;
  }

  void configure(const Params& p, const StageContext& ctx) override {
    track_ = p.get_bool("track");
    if (track_ && (!ctx.camera || !ctx.map))
      throw ConfigError("track", "is true, which needs the pipeline's 'camera:' and 'map:' (the prediction "
                                 "projects the map's markers into the image)");
    const std::filesystem::path model =
        p.has("model") ? std::filesystem::path(p.get_path("model")) : std::filesystem::path(YOLOV8_SHIPPED_MODEL);
    std::filesystem::path meta = p.has("metadata") ? p.get_path("metadata") : yv::sidecar_path(model);
    if (!meta.empty()) {
      try {
        spec_ = yv::load_model_spec(meta);
      } catch (const std::exception& e) {
        throw ConfigError("metadata", e.what());
      }
    }
    {
      // OpenCV's importer reads tensors past their end when a shape claims more data than the
      // file holds (a heap overflow on a damaged file): the structure is checked first.
      std::ifstream in(model, std::ios::binary);
      if (!in) throw ConfigError("model", "cannot read " + model.string());
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      try {
        yv::check_onnx_structure(bytes);
      } catch (const std::runtime_error& e) {
        throw ConfigError("model", model.string() + " is not a valid ONNX model: " + e.what());
      }
    }
    try {
      net_ = cv::dnn::readNetFromONNX(model.string());
    } catch (const cv::Exception& e) {
      throw ConfigError("model", "OpenCV cannot load " + model.string() + ": " + e.what());
    }
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    threads_ = static_cast<int>(p.get_int("threads"));
    cv::setNumThreads(threads_);
    out_names_ = net_.getUnconnectedOutLayersNames();

    const std::string layout = p.get_string("layout");
    if (layout == "raw") spec_.layout = yv::Layout::kRaw;
    if (layout == "detect") spec_.layout = yv::Layout::kDetect, spec_.nkpt = 0;
    if (layout == "pose") spec_.layout = yv::Layout::kPose, spec_.nkpt = 4;
    if (p.has("ids")) {
      spec_.ids.clear();
      for (auto v : p.get_int_list("ids")) spec_.ids.push_back(static_cast<int>(v));
      if (spec_.nc == 0) spec_.nc = static_cast<int>(spec_.ids.size());
      if (static_cast<int>(spec_.ids.size()) != spec_.nc)
        throw ConfigError("ids", std::to_string(spec_.ids.size()) + " ids for a model of " + std::to_string(spec_.nc) +
                                     " classes");
    }
    if (meta.empty() && layout == "auto") {
      // No sidecar: one output is ultralytics' decoded layout; several are raw heads.
      spec_.layout = out_names_.size() == 1 ? yv::Layout::kDetect : yv::Layout::kRaw;
      if (spec_.layout == yv::Layout::kRaw)
        throw ConfigError("metadata", "a raw-head model needs its sidecar YAML (nc, reg_max, strides): none beside " +
                                          model.string());
    }
    if (p.has("input_size")) {
      const auto v = p.get_int_list("input_size");
      spec_.input_width = static_cast<int>(v[0]);
      spec_.input_height = static_cast<int>(v[1]);
    }
    if (spec_.input_width <= 0 || spec_.input_height <= 0)
      throw ConfigError("input_size", "unknown: give input_size: [width, height] (the model has no sidecar)");
    if (spec_.input_width % 32 || spec_.input_height % 32)
      throw ConfigError("input_size", "[" + std::to_string(spec_.input_width) + ", " +
                                          std::to_string(spec_.input_height) + "] must be multiples of 32");
    if (spec_.layout == yv::Layout::kRaw) {
      // Outputs by name (box8 cls8 kpt8 ...), in the order the decoder wants.
      if (spec_.outputs.empty()) spec_.outputs = out_names_;
      for (const auto& name : spec_.outputs)
        if (std::find(out_names_.begin(), out_names_.end(), name) == out_names_.end())
          throw ConfigError("model", "the model has no output '" + name + "' that its sidecar names");
      out_names_ = spec_.outputs;
    } else if (out_names_.size() != 1) {
      throw ConfigError("layout", std::string(yv::to_string(spec_.layout)) + " layout needs a model with one output, "
                                      "this one has " + std::to_string(out_names_.size()));
    }

    // The model's own operating threshold (its family's, for a class-agnostic model) unless the
    // pipeline gives one.
    const std::string family = p.has("family") ? p.get_string("family") : spec_.family;
    const double conf =
        p.has("confidence") ? p.get_double("confidence") : yv::operating_confidence(spec_, family);
    confidence_ = static_cast<float>(conf);
    nms_iou_ = static_cast<float>(p.get_double("nms_iou"));
    duplicate_iou_ = static_cast<float>(p.get_double("duplicate_iou"));
    max_det_ = static_cast<std::size_t>(p.get_int("max_detections"));
    id_offset_ = static_cast<int>(p.get_int("id_offset"));
    refine_ = p.get_bool("refine");
    fallback_ = p.has("fallback_confidence") ? p.get_double("fallback_confidence") : conf;
    edge_margin_ = p.get_double("edge_margin_px");
    keep_unknown_ = p.get_bool("keep_unknown_ids");
    decode_min_side_ = p.get_double("decode_min_side");
    target_class_ = -1;
    if (spec_.class_agnostic) {
      const auto f = std::find(spec_.families.begin(), spec_.families.end(), family);
      if (f == spec_.families.end())
        throw ConfigError(p.has("family") ? "family" : "metadata",
                          "the model finds markers of " + yolotag::apriltag::join_names(spec_.families) + ", not " +
                              family);
      // A one-class model finds markers of all its families; the decode keeps the family's.
      target_class_ = spec_.nc == 1 ? 0 : static_cast<int>(f - spec_.families.begin());
    }
    // Only a code reader needs it (a family without a square border has none, and throws there).
    const auto code_max_hamming = [&] {
      return p.has("code_max_hamming") ? static_cast<int>(p.get_int("code_max_hamming"))
                                       : yolotag::apriltag::CodeReader::default_max_hamming(family);
    };
    // The region decoders of the whole frame's candidates (a pool, one per worker) and the
    // tracker's are alike.
    const int decode_max_hamming = static_cast<int>(p.get_int("decode_max_hamming"));
    const auto make_decoder = [family, decode_max_hamming] {
      return std::make_unique<yv::RegionDecoder>(family, decode_max_hamming, 0.0);
    };
    decoder_.reset();
    decoder_pool_.reset();
    code_reader_.reset();
    try {
      decode_margin_ = p.has("decode_margin") ? p.get_double("decode_margin") : yv::RegionDecoder::default_margin(family);
      if (p.get_bool("decode")) {
        decoder_pool_ = std::make_unique<yv::RegionDecoderPool>(make_decoder);
        // One decoder per thread now, not on the first frame (each builds the family's tables).
        std::vector<yv::RegionDecoderPool::Lease> warm;
        for (int t = 0; t < threads_; ++t) warm.push_back(decoder_pool_->borrow());
      }
      if (spec_.class_agnostic && p.get_bool("read_code")) {
        code_reader_ = std::make_unique<yolotag::apriltag::CodeReader>(
            family, code_max_hamming());
        code_refine_ = yv::RefineOptions{};
        code_refine_.inside_darker = code_reader_->reversed_border() ? -1 : 1;
      }
    } catch (const std::exception& e) {
      throw ConfigError(p.has("family") ? "family" : "metadata", e.what());
    }
    soft_limits_.reset();
    if (code_reader_ && p.get_bool("soft_read")) {
      const std::optional<yolotag::apriltag::SoftLimits> d = yolotag::apriltag::CodeReader::default_soft_limits(family);
      if (p.has("soft_max_distance") != p.has("soft_min_gap") && !d)
        throw ConfigError(p.has("soft_max_distance") ? "soft_min_gap" : "soft_max_distance",
                          family + " has no default soft-read limits: give both soft_max_distance and soft_min_gap");
      if (d || p.has("soft_max_distance")) {
        yolotag::apriltag::SoftLimits l = d.value_or(yolotag::apriltag::SoftLimits{});
        if (p.has("soft_max_distance")) l.max_distance = p.get_double("soft_max_distance");
        if (p.has("soft_min_gap")) l.min_gap = p.get_double("soft_min_gap");
        soft_limits_ = l;
      }
    }
    blurred_reader_.reset();
    if (code_reader_ && p.get_bool("blurred_read")) {
      blurred_limits_ = yolotag::apriltag::BlurredCodeReader::default_limits(family).value_or(
          yolotag::apriltag::BlurredLimits{});
      if (p.has("blurred_min_log_ratio")) blurred_limits_.min_log_ratio = p.get_double("blurred_min_log_ratio");
      if (p.has("blurred_min_explained")) blurred_limits_.min_explained = p.get_double("blurred_min_explained");
      blurred_min_score_ = static_cast<float>(
          p.has("blurred_min_score") ? p.get_double("blurred_min_score") : std::max(spec_.confidence, 0.0));
      try {
        blurred_reader_ = std::make_unique<yolotag::apriltag::BlurredCodeReader>(family, spec_.families);
      } catch (const std::exception& e) {
        throw ConfigError("metadata", e.what());
      }
    }
    map_ids_.clear();
    map_max_hamming_ = -1;
    if (code_reader_ && p.get_bool("read_map_codes") && ctx.map && ctx.map->family() == family) {
      for (const yolotag::Landmark& lm : ctx.map->landmarks()) map_ids_.push_back(lm.id);
      map_max_hamming_ = p.has("map_code_max_hamming") ? static_cast<int>(p.get_int("map_code_max_hamming"))
                                                       : code_reader_->default_max_hamming_among(map_ids_);
      map_soft_ = {p.get_double("map_soft_max_distance"), p.get_double("map_soft_min_gap")};
    }
    track_reader_.reset();
    tracker_.reset();
    schedule_.reset();
    counts_ = {};
    if (track_) {
      // In the frames between network runs the code is the only evidence: read through the
      // predicted corners for every model (the lab model too), libapriltag where that fails.
      try {
        track_reader_ = std::make_unique<yolotag::apriltag::CodeReader>(
            family, code_max_hamming());
      } catch (const std::exception& e) {
        throw ConfigError(p.has("family") ? "family" : "metadata", e.what());
      }
      decoder_ = make_decoder();
      yv::RegionTrackerOptions o;
      o.decode_margin = decode_margin_;
      o.decode_min_side = p.get_double("track_min_side");
      o.search_px = p.get_double("track_search_px");
      o.refine = refine_;
      tracker_ = std::make_unique<yv::RegionTracker>(decoder_.get(), track_reader_.get(), o);
      schedule_ = std::make_unique<yv::TrackSchedule>(static_cast<int>(p.get_int("full_every")));
    }
    decode_full_ = p.get_bool("decode");
    if (spec_.nc <= 0 && spec_.layout != yv::Layout::kRaw) {
      throw ConfigError("ids", "the number of classes is unknown: give ids (one per class) or a sidecar");
    }
    stage_ = ctx.stage;
    // One inference on a blank input: OpenCV allocates its buffers on the first forward, and
    // the output shapes tell (or check) the layout before any frame arrives.
    const cv::Mat blank(spec_.input_height, spec_.input_width, CV_8UC3, cv::Scalar::all(spec_.pad_value));
    std::vector<cv::Mat> outs;
    try {
      outs = run_network(blank);
    } catch (const cv::Exception& e) {
      throw ConfigError("input_size", "the model does not run at " + std::to_string(spec_.input_width) + "x" +
                                          std::to_string(spec_.input_height) + ": " + e.what());
    }
    if (spec_.layout != yv::Layout::kRaw) {
      const cv::Mat& o = outs.at(0);
      const int c = o.dims == 3 ? std::min(o.size[1], o.size[2]) : -1;
      if (layout == "auto" && meta.empty() && spec_.nc > 0) {
        if (c == 4 + spec_.nc) spec_.layout = yv::Layout::kDetect, spec_.nkpt = 0;
        else if (c == 4 + spec_.nc + 12) spec_.layout = yv::Layout::kPose, spec_.nkpt = 4;
      }
      const int want = 4 + spec_.nc + (spec_.layout == yv::Layout::kPose ? 12 : 0);
      if (c != want)
        throw ConfigError(meta.empty() ? "ids" : "metadata",
                          "the model's output has " + std::to_string(c) + " channels; " +
                              yv::to_string(spec_.layout) + " with " + std::to_string(spec_.nc) +
                              " classes needs " + std::to_string(want));
    }
    try {
      (void)decode_outputs(outs);
    } catch (const std::exception& e) {
      throw ConfigError("model", std::string("outputs do not match the layout: ") + e.what());
    }
    const std::string corners = p.get_string("corners");
    if (corners == "keypoints" && spec_.nkpt != 4)
      throw ConfigError("corners", "keypoints requested but the model has no corner keypoints");
    use_kpts_ = corners != "box" && spec_.nkpt == 4;
    if (spec_.class_agnostic && !use_kpts_)
      throw ConfigError("corners", "a class-agnostic model's id is read through its keypoints: corners: box "
                                   "cannot be used with it");
  }

  bool wants_prediction() const override { return track_; }

  std::vector<Detection> detect_with_prediction(const Frame& frame, const MarkerPrediction& prediction) override {
    if (!track_ || frame.image.empty()) return detect(frame);
    using Reason = yv::TrackSchedule::Reason;
    Reason why = schedule_->before_regions(prediction);
    cv::Mat grey;
    if (why == Reason::kTrack) {
      grey = grey_of(frame);
      yv::RegionResult r = tracker_->confirm(grey, prediction);
      counts_.dropped += static_cast<std::uint64_t>(r.dropped);
      why = schedule_->after_regions(prediction, r);
      if (why == Reason::kTrack) {
        ++counts_.tracked;
        counts_.by_code += static_cast<std::uint64_t>(r.by_code);
        counts_.by_apriltag += static_cast<std::uint64_t>(r.by_apriltag);
        schedule_->tracked(prediction, r);
        return std::move(r.confirmed);
      }
    }
    ++counts_.network[static_cast<int>(why)];
    std::vector<Detection> found = detect_whole(frame, grey);
    schedule_->network_ran(prediction, found);
    return found;
  }

  void close() override {
    if (track_ && schedule_) {
      const auto& n = counts_.network;
      using Reason = yv::TrackSchedule::Reason;
      std::cerr << stage_ << " (yolov8): tracking: " << counts_.tracked << " frames decoded in the predicted regions only ("
                << counts_.by_code << " markers by the code through the predicted corners, " << counts_.by_apriltag
                << " by libapriltag in the region); the network on "
                << n[int(Reason::kNoPrediction)] + n[int(Reason::kPeriodic)] + n[int(Reason::kEntering)] +
                       n[int(Reason::kMiss)]
                << " frames (" << n[int(Reason::kNoPrediction)] << " no good prediction, " << n[int(Reason::kPeriodic)]
                << " every full_every, " << n[int(Reason::kEntering)] << " a marker entering, " << n[int(Reason::kMiss)]
                << " a predicted marker not confirmed); " << counts_.dropped
                << " decodes dropped (disagreeing with the prediction)\n";
      schedule_.reset();
    }
  }

  std::vector<Detection> detect(const Frame& frame) override { return detect_whole(frame, cv::Mat()); }

 private:
  // The network on the whole frame, then the hybrid's decoding of what it found. `grey`: the
  // frame in grey when the caller has it already, else empty.
  std::vector<Detection> detect_whole(const Frame& frame, cv::Mat grey) {
    if (frame.image.empty()) return {};
    cv::Mat bgr;
    if (frame.image.type() == CV_8UC3) bgr = frame.image;
    else if (frame.image.type() == CV_8UC1) cv::cvtColor(frame.image, bgr, cv::COLOR_GRAY2BGR);
    else throw StageError(stage_, "yolov8 expects CV_8UC3 BGR or CV_8UC1 images");
    const yv::Letterbox lb = yv::letterbox_params(bgr.cols, bgr.rows, spec_.input_width, spec_.input_height);
    std::vector<yv::Candidate> cands;
    try {
      cands = decode_outputs(run_network(yv::letterbox(bgr, lb, spec_.pad_value)));
    } catch (const std::exception& e) {
      throw StageError(stage_, std::string("inference failed: ") + e.what());
    }
    cands = yv::nms(std::move(cands), nms_iou_, true, max_det_ * 2);
    if (grey.empty() && (decode_full_ || refine_ || code_reader_)) grey = grey_of(frame);
    std::vector<yv::Candidate> mine;
    for (yv::Candidate& c : cands) {
      // A class-agnostic model's class is the family: other families' markers are not ours
      // (a one-class model's markers all are candidates; the decode rejects other families).
      if (spec_.class_agnostic && c.cls != target_class_) continue;
      yv::to_image(&c, lb);
      mine.push_back(c);
    }
    // Each candidate's decode, refinement and reads are independent of the others': on the
    // threads the network ran on, which are idle now.
    std::vector<std::optional<Item>> examined(mine.size());
    const auto examine_range = [&](const cv::Range& range) {
      std::optional<yv::RegionDecoderPool::Lease> lease;
      if (decode_full_) lease.emplace(decoder_pool_->borrow());
      for (int i = range.start; i < range.end; ++i)
        examined[static_cast<std::size_t>(i)] = examine(mine[static_cast<std::size_t>(i)], grey, frame,
                                                        lease ? lease->get() : nullptr);
    };
    const int n = static_cast<int>(mine.size());
    if (threads_ > 1 && n > 1) {
      std::exception_ptr failure;
      std::mutex failure_mutex;
      cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
        try {
          examine_range(r);
        } catch (...) {
          const std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
      }, n);
      if (failure) std::rethrow_exception(failure);
    } else {
      examine_range(cv::Range(0, n));
    }

    std::vector<Item> items;
    for (std::optional<Item>& e : examined) {
      if (!e) continue;
      // Class-aware NMS can leave boxes of two classes on one marker: once a marker has
      // decoded, a weaker box over it is a duplicate.
      if (decode_full_) {
        bool covered = false;
        for (const Item& k : items)
          covered = covered || (k.decoded && overlap(k.det.box, e->network_box) > duplicate_iou_);
        if (covered) continue;
      }
      items.push_back(std::move(*e));
    }
    // One detection per marker: decoded before undecoded, then by score.
    std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
      if (a.decoded != b.decoded) return a.decoded;
      return a.det.confidence > b.det.confidence;
    });
    std::vector<Detection> out;
    std::vector<const Item*> kept;
    for (const Item& it : items) {
      bool dup = false;
      for (const Item* k : kept) {
        if (overlap(k->det.box, it.det.box) > duplicate_iou_) {
          dup = true;
          break;
        }
      }
      if (dup) continue;
      kept.push_back(&it);
      if (kept.size() >= max_det_) break;
    }
    for (const Item* k : kept) out.push_back(k->det);
    return out;
  }

  struct Item {
    Detection det;
    cv::Rect2d network_box;  // the network's box, before a decode replaced it
    bool decoded = false;
  };

  // One candidate of the network (in image coordinates): its decode in the region, else its
  // corners refined and its code read through them; nullopt where it is not kept. Touches no
  // state but `decoder`'s, so candidates can be examined in parallel.
  std::optional<Item> examine(const yv::Candidate& c, const cv::Mat& grey, const Frame& frame,
                              const yv::RegionDecoder* decoder) const {
    Item it;
    it.network_box = cv::Rect2d(c.box.x, c.box.y, c.box.width, c.box.height);
    Detection& d = it.det;
    d.detector = "yolov8";
    d.confidence = c.score;
    d.box = cv::Rect2d(c.box.x, c.box.y, c.box.width, c.box.height);
    d.id = spec_.class_agnostic ? -1 : class_to_id(c.cls);
    if (decoder) {
      if (auto m = decoder->decode(grey, d.box, decode_margin_, decode_min_side_)) {
        if (!spec_.class_agnostic && !keep_unknown_ && !known_id(m->id)) return std::nullopt;
        d.id = m->id;
        d.corners = m->corners;
        d.box = box_of(d.corners);
        it.decoded = true;
      }
    }
    if (!it.decoded) {
      if (decoder && c.score < fallback_) return std::nullopt;
      if (spec_.class_agnostic && !code_reader_) return std::nullopt;  // no id without a decode
      // A marker cut by the image edge never decodes, and the network's corners for it are
      // guesses: in the sim's flights, detections within 10 px of the border had corners
      // 4-6 px off on average (one pulled a pose by 10 cm), those further in 0.14 px. A
      // class-agnostic model's such marker is kept only where its corners could be measured
      // (each edge's visible part re-found) and its code reads through them.
      const bool at_border = edge_margin_ > 0 && near_border(d.box, frame.image.cols, frame.image.rows, edge_margin_);
      if (at_border && !(spec_.class_agnostic && refine_)) return std::nullopt;
      if (use_kpts_ && c.has_kpts) {
        for (int k = 0; k < 4; ++k) d.corners[k] = cv::Point2d(c.kpts[k].x, c.kpts[k].y);
      } else {
        const cv::Rect2d& b = d.box;
        d.corners = {cv::Point2d(b.x, b.y), cv::Point2d(b.x + b.width, b.y),
                     cv::Point2d(b.x + b.width, b.y + b.height), cv::Point2d(b.x, b.y + b.height)};
      }
      if (!spec_.class_agnostic) {
        if (refine_) yv::refine_corners(grey, &d.corners);
      } else {
        // The network's corners come in the image-based order; the code says which is the
        // tag's top-left (rotation), and a crop whose bits match no code is not a marker.
        const std::array<cv::Point2d, 4> net_corners = d.corners;
        yv::RefineOptions ro = code_refine_;
        ro.allow_cut = at_border;
        bool measured = refine_ && yv::refine_corners(grey, &d.corners, ro);
        yolotag::apriltag::CodeReading r;
        if (!at_border || measured) r = code_reader_->read(grey, d.corners);
        // Where that did not read, the network's corners may be further off than the fine
        // search reaches (large, steeply tilted markers: 5-20 % of the side): search wider.
        std::optional<std::array<cv::Point2d, 4>> wide;
        if (!r.ok && refine_) {
          wide = net_corners;
          if (yv::refine_corners_wide(grey, &*wide, ro)) {
            const yolotag::apriltag::CodeReading rw = code_reader_->read(grey, *wide);
            if (rw.ok) r = rw, d.corners = *wide, measured = true;
          } else {
            wide.reset();
          }
        }
        // Blur leaves bits near the threshold, which the bit-by-bit read gets wrong: weigh
        // each by how clearly it lies on its side.
        const bool bit_read = r.ok;
        if (!r.ok && soft_limits_ && measured)
          r = code_reader_->read_soft(grey, d.corners, *soft_limits_);
        if (!r.ok && soft_limits_ && wide) {
          const yolotag::apriltag::CodeReading rw = code_reader_->read_soft(grey, *wide, *soft_limits_);
          if (rw.ok) r = rw, d.corners = *wide, measured = true;
        }
        // Few candidate codes tolerate more errors (blur, noise) at the same risk: the map's
        // codes, bit by bit, then softly; also through the network's corners where blur left
        // no edge to refine, since the template fit below then measures them (or drops the
        // marker). Never through unmeasured corners at the border.
        if (!r.ok && !map_ids_.empty() && (!at_border || measured)) {
          if (map_max_hamming_ > 0) r = code_reader_->read_among(grey, d.corners, map_ids_, map_max_hamming_);
          if (!r.ok) r = code_reader_->read_soft_among(grey, d.corners, map_ids_, map_soft_);
        }
        if (!r.ok && !map_ids_.empty() && wide) {
          const yolotag::apriltag::CodeReading rw = code_reader_->read_soft_among(grey, *wide, map_ids_, map_soft_);
          if (rw.ok) r = rw, d.corners = *wide, measured = true;
        }
        // Blur across the cells: the code whose whole modelled image fits best, through the measured
        // corners, the wide search's, or the network's where blur left no edge to refine (the fit
        // below then measures them). Never through unmeasured corners at the border.
        std::optional<yv::BlurredMarker> by_likelihood;
        if (!r.ok && blurred_reader_ && c.score >= blurred_min_score_ && (!at_border || measured)) {
          by_likelihood = yv::read_blurred_marker(grey, d.corners, *blurred_reader_, blurred_limits_);
          if (!by_likelihood && wide) by_likelihood = yv::read_blurred_marker(grey, *wide, *blurred_reader_, blurred_limits_);
          if (by_likelihood) {
            // Its corners are fitted already, in the tag's order.
            d.id = by_likelihood->id;
            d.corners = by_likelihood->corners;
            d.box = box_of(d.corners);
            return it;
          }
        }
        if (!r.ok) return std::nullopt;  // at the border: never read through unmeasured corners
        const bool read_blurred = !bit_read;  // softly, or against the map's codes
        d.id = r.id;
        d.corners = yolotag::apriltag::CodeReader::tag_corners(d.corners, r.rotation);
        if (read_blurred) {
          // A marker that reads only softly is mostly blurred across its cells: its edges'
          // steps are pulled by the cells beside them (on the hard flights its corners were
          // 1.0-1.3 px off, the quad 2 % too large). Its code now known, its corners are fitted
          // to its whole blurred image instead (0.2-0.3 px there); dropped where that fit does
          // not hold. Where the fit finds the blur small against a cell (a large marker read
          // softly for noise or glare), the edges' steps are the edges: they stay.
          const yv::TemplateFit fit = yv::fit_tag_template(
              grey, d.corners, yolotag::apriltag::family_tag_image(code_reader_->family(), d.id));
          if (!fit.ok) return std::nullopt;
          if (fit.sigma_cells >= kFitMinBlurCells) d.corners = fit.corners;
        }
        d.box = box_of(d.corners);
      }
    }
    return it;
  }

  // The frame in grey (a view of it when it is grey already).
  cv::Mat grey_of(const Frame& frame) const {
    if (frame.image.type() == CV_8UC1) return frame.image;
    if (frame.image.type() != CV_8UC3) throw StageError(stage_, "yolov8 expects CV_8UC3 BGR or CV_8UC1 images");
    cv::Mat grey;
    cv::cvtColor(frame.image, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }

  static bool near_border(const cv::Rect2d& b, int width, int height, double margin) {
    return b.x < margin || b.y < margin || b.x + b.width > width - 1 - margin || b.y + b.height > height - 1 - margin;
  }
  static double overlap(const cv::Rect2d& a, const cv::Rect2d& b) {
    const double inter = (a & b).area(), uni = a.area() + b.area() - inter;
    return uni > 0 ? inter / uni : 0.0;
  }
  static cv::Rect2d box_of(const std::array<cv::Point2d, 4>& c) {
    double x0 = c[0].x, y0 = c[0].y, x1 = x0, y1 = y0;
    for (const auto& q : c) x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
    return cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
  }

  std::vector<cv::Mat> run_network(const cv::Mat& input) {
    net_.setInput(yv::input_blob(input));
    std::vector<cv::Mat> outs;
    net_.forward(outs, out_names_);
    return outs;
  }

  std::vector<yv::Candidate> decode_outputs(const std::vector<cv::Mat>& outs) const {
    if (spec_.layout == yv::Layout::kRaw) return yv::decode_raw(outs, spec_, confidence_);
    const int nkpt = spec_.layout == yv::Layout::kPose ? 4 : 0;
    return yv::decode_ultralytics(outs.at(0), spec_.nc, nkpt, confidence_);
  }

  int class_to_id(int cls) const {
    if (!spec_.ids.empty()) return spec_.ids.at(static_cast<std::size_t>(cls));
    return cls + id_offset_;
  }
  bool known_id(int id) const {
    if (!spec_.ids.empty()) return std::find(spec_.ids.begin(), spec_.ids.end(), id) != spec_.ids.end();
    return id >= id_offset_ && id < id_offset_ + spec_.nc;
  }

  yv::ModelSpec spec_;
  cv::dnn::Net net_;
  std::vector<std::string> out_names_;
  std::unique_ptr<yv::RegionDecoder> decoder_;  // track: true, the predicted regions'
  std::unique_ptr<yv::RegionDecoderPool> decoder_pool_;  // decode: true, the whole frame's candidates
  std::unique_ptr<yolotag::apriltag::CodeReader> code_reader_;
  yv::RefineOptions code_refine_;  // the refinement before a code read: the family's polarity
  std::optional<yolotag::apriltag::SoftLimits> soft_limits_;  // none: no soft-decision read
  std::unique_ptr<yolotag::apriltag::BlurredCodeReader> blurred_reader_;  // none: no blurred read
  yolotag::apriltag::BlurredLimits blurred_limits_;
  float blurred_min_score_ = 0.f;
  yolotag::apriltag::SoftLimits map_soft_;  // read_map_codes: the soft read against the map's ids
  std::vector<int> map_ids_;  // read_map_codes: the map's ids, read with map_max_hamming_ errors
  int map_max_hamming_ = -1;  // < 0: no reading against the map
  // Tracking (track: true): the code reader of the predicted regions, the regions' decoding and
  // when the network runs; what happened, printed at close.
  std::unique_ptr<yolotag::apriltag::CodeReader> track_reader_;
  std::unique_ptr<yv::RegionTracker> tracker_;
  std::unique_ptr<yv::TrackSchedule> schedule_;
  struct {
    std::uint64_t tracked = 0, by_code = 0, by_apriltag = 0, dropped = 0;
    std::uint64_t network[5] = {0, 0, 0, 0, 0};  // by TrackSchedule::Reason
  } counts_;
  bool track_ = false, decode_full_ = true;
  int target_class_ = -1;  // class-agnostic model: the class of the configured family
  std::string stage_;
  float confidence_ = 0.5f, nms_iou_ = 0.5f, duplicate_iou_ = 0.6f;
  std::size_t max_det_ = 64;
  int id_offset_ = 0, threads_ = 2;
  bool use_kpts_ = true, refine_ = true, keep_unknown_ = false;
  double fallback_ = 0.5, edge_margin_ = 10.0, decode_margin_ = 0.3, decode_min_side_ = 40.0;
};

}  // namespace

YOLOTAG_PLUGIN(Yolov8Detector, "yolov8", yolotag::PluginKind::kDetector, "1.0.0",
               "YOLOv8 ONNX marker detector (OpenCV DNN, CPU), with optional full-resolution decoding in each region",
               yolotag::kUsesPrediction)

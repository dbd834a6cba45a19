#include "yolotag_eval/detection_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "csv_table.hpp"
#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

std::vector<MarkerObservation> parse_marker_csv(const std::string& text, const std::string& name) {
  detail::CsvTable table(text, name, /*require_rows=*/false);
  const auto cols = table.require({"frame", "id", "x0", "y0", "x1", "y1", "x2", "y2", "x3", "y3"});
  const auto t_col = table.column("t");
  const auto conf_col = table.column("confidence");
  std::vector<MarkerObservation> out;
  out.reserve(table.rows().size());
  for (const auto& row : table.rows()) {
    MarkerObservation m;
    m.line = row.line;
    const double frame = table.number(row, cols[0]);
    const double id = table.number(row, cols[1]);
    if (frame != std::floor(frame) || id != std::floor(id))
      throw InputError(name, row.line, "'frame' and 'id' must be integers");
    m.frame = static_cast<std::int64_t>(frame);
    m.id = static_cast<int>(id);
    if (t_col) m.t = table.number(row, *t_col);
    if (conf_col) m.confidence = table.number(row, *conf_col);
    for (int k = 0; k < 4; ++k)
      m.corners[static_cast<std::size_t>(k)] = {table.number(row, cols[2 + 2 * k]),
                                                 table.number(row, cols[3 + 2 * k])};
    out.push_back(m);
  }
  return out;
}

std::vector<MarkerObservation> read_marker_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot open file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return parse_marker_csv(buf.str(), path.string());
}

namespace {

struct Box {
  double x0, y0, x1, y1;
};

Box box_of(const MarkerObservation& m) {
  Box b{m.corners[0].x(), m.corners[0].y(), m.corners[0].x(), m.corners[0].y()};
  for (const auto& c : m.corners) {
    b.x0 = std::min(b.x0, c.x());
    b.y0 = std::min(b.y0, c.y());
    b.x1 = std::max(b.x1, c.x());
    b.y1 = std::max(b.y1, c.y());
  }
  return b;
}

double iou(const Box& a, const Box& b) {
  const double iw = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
  const double ih = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  if (iw <= 0 || ih <= 0) return 0.0;
  const double inter = iw * ih;
  const double uni = (a.x1 - a.x0) * (a.y1 - a.y0) + (b.x1 - b.x0) * (b.y1 - b.y0) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace

DetectionScore score_detections(const std::vector<MarkerObservation>& detections,
                                const std::vector<MarkerObservation>& ground_truth, double min_iou) {
  DetectionScore s;
  s.min_iou = min_iou;
  s.n_gt = ground_truth.size();
  s.n_detections = detections.size();
  std::map<std::int64_t, std::vector<std::size_t>> det_by_frame, gt_by_frame;
  for (std::size_t i = 0; i < detections.size(); ++i) det_by_frame[detections[i].frame].push_back(i);
  for (std::size_t i = 0; i < ground_truth.size(); ++i) gt_by_frame[ground_truth[i].frame].push_back(i);

  std::vector<double> corner_err;
  for (auto& [frame, dets] : det_by_frame) {
    const auto git = gt_by_frame.find(frame);
    if (git == gt_by_frame.end()) continue;  // every detection in this frame is a false positive
    const auto& gts = git->second;
    std::vector<bool> used(gts.size(), false);
    std::stable_sort(dets.begin(), dets.end(), [&](std::size_t a, std::size_t b) {
      return detections[a].confidence > detections[b].confidence;
    });
    for (std::size_t di : dets) {
      const auto& d = detections[di];
      const Box db = box_of(d);
      double best = min_iou;
      std::size_t best_k = gts.size();
      bool overlaps_other_id = false;
      for (std::size_t k = 0; k < gts.size(); ++k) {
        const auto& g = ground_truth[gts[k]];
        const double o = iou(db, box_of(g));
        if (g.id != d.id) {
          overlaps_other_id |= o >= min_iou;
          continue;
        }
        if (!used[k] && o >= best) {
          best = o;
          best_k = k;
        }
      }
      if (best_k == gts.size()) {
        s.wrong_id += overlaps_other_id ? 1 : 0;
        continue;
      }
      used[best_k] = true;
      ++s.matched;
      const auto& g = ground_truth[gts[best_k]];
      for (std::size_t c = 0; c < 4; ++c) corner_err.push_back((d.corners[c] - g.corners[c]).norm());
    }
  }
  if (s.n_gt > 0) s.recall = static_cast<double>(s.matched) / static_cast<double>(s.n_gt);
  if (s.n_detections > 0) s.precision = static_cast<double>(s.matched) / static_cast<double>(s.n_detections);
  if (!corner_err.empty()) {
    double sum = 0, sum2 = 0, mx = 0;
    for (double e : corner_err) {
      sum += e;
      sum2 += e * e;
      mx = std::max(mx, e);
    }
    const double n = static_cast<double>(corner_err.size());
    s.corner_mean_px = sum / n;
    s.corner_rmse_px = std::sqrt(sum2 / n);
    s.corner_max_px = mx;
  }
  return s;
}

}  // namespace yolotag::eval

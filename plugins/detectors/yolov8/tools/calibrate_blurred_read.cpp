// calibrate-blurred-read: chooses the acceptance limits of the blurred read
// (apriltag::BlurredCodeReader) per family on a generated validation chunk, never on a test set.
// Each read is the detector's (read_blurred_marker): the nearest code through the given corners,
// the corners fitted to its image, and the read through the fitted corners, whose statistics the
// limits are chosen on.
// As train/gen/calibrate_soft_decode.py does for the soft read: per family it reads every marker
// of that family through its true corners and through corners jittered as a network's are
// (positives), and counts what a limit would accept wrongly:
// - random quads (10-200 px, any rotation, corners jittered 20 %) lying on no marker;
// - markers of the other families read as this family.
// Each marker's true quad shifted by one cell along either edge (a network's corners a cell off)
// counts as a positive: the fit may bring its corners back onto the marker. A positive read is
// right when it has the marker's id and its corners lie within half a cell of the true ones (mean).
// A limit (min_log_ratio T, min_explained E) is usable when it accepts none of those and no
// positive with a wrong id, and so does the next smaller T at the same E (a step of room); of
// the usable ones it chooses the one that reads the most positives. A read counts as accepted
// when it passes the limit and the reader's guards (BlurredCodeReader::guard, rivals: the other
// three families). Every read goes to --out.
//
//   calibrate-blurred-read --chunk data/agnostic/val_0000000 [--random 10] [--out reads.csv]

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>

#include <opencv2/imgcodecs.hpp>

#include "blurred_marker.hpp"
#include "image_set_markers.hpp"
#include "tool_main.hpp"
#include "yolotag/apriltag/blurred_code_reader.hpp"
#include "yolotag/apriltag/code_reader.hpp"
#include "yolotag/apriltag/tag_image.hpp"

namespace {

namespace fs = std::filesystem;
using yolotag::apriltag::BlurredCodeReader;
using yolotag::apriltag::BlurredReading;
using Quad = std::array<cv::Point2d, 4>;

const char* kUsage =
    "usage: calibrate-blurred-read --chunk DIR [--random N] [--out FILE.csv] [--seed S]\n"
    "  DIR holds markers_val.csv and images/val/ (a validation chunk of train/gen/generate.py)\n";
void usage(const std::string& why) { yolotag::tools::usage_exit("calibrate-blurred-read", why, kUsage); }

const std::vector<std::string> kFamilies = {"tag36h11", "tag25h9", "tagStandard41h12", "tag16h5"};
const std::vector<double> kRatios = {10, 15, 20, 30, 40, 60, 80, 120, 160};
const std::vector<double> kExplained = {0.5, 0.6, 0.7, 0.8, 0.85, 0.9};

struct Read {
  bool positive = false;
  bool right = false;  // positives: the id read is the marker's
  bool guarded = false;  // refused by a guard
  double log_ratio = 0, explained = 0;
};

Quad quad_of(const yolotag::tools::SetMarker& m) {
  Quad q;
  for (std::size_t k = 0; k < 4; ++k) q[k] = {m.corners[k].x(), m.corners[k].y()};
  return q;
}

std::vector<Quad> random_quads(std::mt19937_64& rng, int w, int h, const std::vector<cv::Rect2d>& boxes, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Quad> out;
  for (int i = 0; i < n; ++i) {
    const double side = 10 + 190 * u(rng);
    if (side >= w || side >= h) continue;
    const double cx = side / 2 + (w - side) * u(rng), cy = side / 2 + (h - side) * u(rng), a = 2 * M_PI * u(rng);
    const double sq[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    Quad q;
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int k = 0; k < 4; ++k) {
      const double px = sq[k][0] * side / 2 * (1 + 0.4 * (u(rng) - 0.5)), py = sq[k][1] * side / 2 * (1 + 0.4 * (u(rng) - 0.5));
      q[static_cast<std::size_t>(k)] = {cx + std::cos(a) * px - std::sin(a) * py, cy + std::sin(a) * px + std::cos(a) * py};
      x0 = std::min(x0, q[static_cast<std::size_t>(k)].x), x1 = std::max(x1, q[static_cast<std::size_t>(k)].x);
      y0 = std::min(y0, q[static_cast<std::size_t>(k)].y), y1 = std::max(y1, q[static_cast<std::size_t>(k)].y);
    }
    const cv::Rect2d b(x0, y0, x1 - x0, y1 - y0);
    bool on_marker = false;
    for (const cv::Rect2d& m : boxes) on_marker = on_marker || (m & b).area() > 0;
    if (!on_marker) out.push_back(q);
  }
  return out;
}

int run(int argc, char** argv) {
  fs::path chunk, out_path;
  int random_per_image = 10;
  unsigned seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--chunk") chunk = yolotag::tools::option_value(argc, argv, &i, usage);
    else if (a == "--out") out_path = yolotag::tools::option_value(argc, argv, &i, usage);
    else if (a == "--random") random_per_image = std::stoi(yolotag::tools::option_value(argc, argv, &i, usage));
    else if (a == "--seed") seed = static_cast<unsigned>(std::stoul(yolotag::tools::option_value(argc, argv, &i, usage)));
    else usage("unknown argument '" + a + "'");
  }
  if (chunk.empty()) usage("--chunk is required");
  const auto by_image = yolotag::tools::read_set_markers(chunk / "markers_val.csv");
  std::map<std::string, std::unique_ptr<BlurredCodeReader>> readers;
  for (const std::string& f : kFamilies) readers[f] = std::make_unique<BlurredCodeReader>(f, kFamilies);
  std::ofstream out;
  if (!out_path.empty()) {
    out.open(out_path);
    if (!out) throw std::runtime_error(out_path.string() + ": cannot write");
    out << "image,kind,family,true_id,id,log_ratio,explained,pixels,sigma_px,guard,right\n";
  }
  std::map<std::string, std::vector<Read>> reads;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, 1);
  double ms = 0;
  std::size_t count = 0;
  auto record = [&](const std::string& image, const std::string& kind, const std::string& family, int true_id,
                    const cv::Mat& grey, const Quad& q, const Quad* truth) {
    const auto t0 = std::chrono::steady_clock::now();
    const BlurredCodeReader& reader = *readers.at(family);
    // The detector's chain (fit_blurred_marker), the limits left to the grid below.
    BlurredReading r;
    Quad fitted = q;
    if (const auto f = yolotag::yolov8::fit_blurred_marker(grey, q, reader)) r = f->reading, fitted = f->corners;
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++count;
    // The guards only where the loosest limit of the grid would accept.
    const bool loose = r.id >= 0 && r.log_ratio >= kRatios.front() && r.explained >= kExplained.front();
    const bool guarded = loose && reader.guard(grey, fitted, r, yolotag::apriltag::BlurredGuards::kRivalsOnly) !=
                                          yolotag::apriltag::BlurredRefusal::kNone;
    Read rd;
    rd.positive = true_id >= 0;
    if (rd.positive && r.id == true_id && truth) {
      const Quad got = yolotag::apriltag::CodeReader::tag_corners(fitted, r.rotation);
      double err = 0;
      for (std::size_t k = 0; k < 4; ++k) err += cv::norm(got[k] - (*truth)[k]) / 4;
      const int wb = yolotag::apriltag::family_tag_image(family, 0).width_at_border;
      rd.right = err <= 0.5 * cv::norm((*truth)[1] - (*truth)[0]) / wb;
    }
    rd.log_ratio = r.log_ratio, rd.explained = r.explained;
    rd.guarded = guarded;
    if (out.is_open())
      out << image << ',' << kind << ',' << family << ',' << true_id << ',' << r.id << ',' << r.log_ratio << ','
          << r.explained << ',' << r.pixels << ',' << r.sigma_px << ',' << (loose ? (guarded ? "refused" : "passed") : "-")
          << ',' << rd.right << '\n';
    if (r.id >= 0) reads[family].push_back(rd);
  };
  for (const auto& [image, markers] : by_image) {
    const fs::path file = chunk / "images" / "val" / image;
    const cv::Mat grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw std::runtime_error(file.string() + ": cannot read the image markers_val.csv names");
    std::vector<cv::Rect2d> boxes;
    for (const auto& m : markers) {
      const Quad q = quad_of(m);
      double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
      for (const auto& p : q) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      boxes.emplace_back(x0, y0, x1 - x0, y1 - y0);
      if (!readers.count(m.family)) continue;
      record(image, "true", m.family, m.id, grey, q, &q);
      Quad j = q;  // a network's corners: 2 % of the side, at least 0.5 px
      const double s = std::max(0.5, 0.02 * m.side);
      for (auto& p : j) p += cv::Point2d(s * noise(rng), s * noise(rng));
      record(image, "jittered", m.family, m.id, grey, j, &q);
      const int wb = yolotag::apriltag::family_tag_image(m.family, 0).width_at_border;
      for (const cv::Point2d dv : {(q[1] - q[0]) / wb, (q[3] - q[0]) / wb}) {
        Quad sh = q;
        for (auto& p : sh) p += dv;
        record(image, "shifted", m.family, m.id, grey, sh, &q);
      }
      for (const std::string& f : kFamilies)
        if (f != m.family) record(image, "other_family", f, -1, grey, q, nullptr);
    }
    for (const Quad& q : random_quads(rng, grey.cols, grey.rows, boxes, random_per_image))
      for (const std::string& f : kFamilies) record(image, "random", f, -1, grey, q, nullptr);
  }
  std::cout << chunk.string() << ": " << by_image.size() << " images, " << count << " reads, " << ms / std::max<std::size_t>(count, 1)
            << " ms each\n";
  for (const std::string& f : kFamilies) {
    const std::vector<Read>& R = reads[f];
    std::size_t npos = 0, nneg = 0;
    for (const Read& r : R) (r.positive ? npos : nneg)++;
    std::cout << "\n" << f << ": " << npos << " positive reads, " << nneg << " negative\n| T | E | right | wrong ids | negatives accepted |\n| --- | --- | --- | --- | --- |\n";
    auto at = [&](double T, double E, std::size_t* right, std::size_t* wrong, std::size_t* neg) {
      *right = *wrong = *neg = 0;
      for (const Read& r : R) {
        if (!(r.log_ratio >= T && r.explained >= E) || r.guarded) continue;
        if (!r.positive) ++*neg;
        else if (r.right) ++*right;
        else ++*wrong;
      }
    };
    double best_T = -1, best_E = -1;
    std::size_t best_right = 0;
    for (std::size_t e = 0; e < kExplained.size(); ++e)
      for (std::size_t t = 0; t < kRatios.size(); ++t) {
        std::size_t right, wrong, neg, r2, w2 = 0, n2 = 0;
        at(kRatios[t], kExplained[e], &right, &wrong, &neg);
        if (t > 0) at(kRatios[t - 1], kExplained[e], &r2, &w2, &n2);
        const bool usable = t > 0 && wrong == 0 && neg == 0 && w2 == 0 && n2 == 0;
        if (usable && right > best_right) best_right = right, best_T = kRatios[t], best_E = kExplained[e];
        std::cout << "| " << kRatios[t] << " | " << kExplained[e] << " | " << right << " | " << wrong << " | " << neg << " |\n";
      }
    if (best_T > 0)
      std::cout << "chosen for " << f << ": min_log_ratio " << best_T << ", min_explained " << best_E << ": " << best_right
                << " of " << npos << " positive reads right\n";
    else
      std::cout << "chosen for " << f << ": none (no usable limit)\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return yolotag::tools::run_reporting_errors("calibrate-blurred-read", [&] { return run(argc, argv); });
}

// bench_template_fit: the cost of one template fit of a blurred marker's corners
// (src/template_fit.hpp), the step that a soft or map read of a blurred marker pays, on markers
// rendered exactly (tests/rendered_tag.hpp): defocused and motion-blurred, at ~31 px and ~80 px,
// started from corners as the edge refinement leaves them. Counters: the fit's iterations and
// its worst corner error (px), so a faster fit that places corners worse shows.
//
//   build/bin/bench_template_fit [--benchmark_repetitions=5]
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "rendered_tag.hpp"
#include "template_fit.hpp"

namespace {

namespace yv = yolotag::yolov8;

enum class Blur { kDefocus, kMotion };

std::array<cv::Point2d, 4> scaled(double scale) {
  // The test's tilted quad (~31 px), scaled about the image's centre.
  const std::array<cv::Point2d, 4> q = {cv::Point2d(62.3, 44.1), cv::Point2d(93.8, 47.6), cv::Point2d(90.2, 78.9),
                                        cv::Point2d(59.4, 75.2)};
  std::array<cv::Point2d, 4> out;
  for (std::size_t i = 0; i < 4; ++i) out[i] = cv::Point2d(80, 60) + (q[i] - cv::Point2d(80, 60)) * scale;
  return out;
}

void BM_TemplateFit(benchmark::State& state) {
  const Blur blur = static_cast<Blur>(state.range(0));
  const double scale = static_cast<double>(state.range(1)) / 100.0;
  const cv::Size size(static_cast<int>(160 * scale), static_cast<int>(120 * scale));
  yolov8_test::Scene s = yolov8_test::render("tag36h11", 211, scaled(scale), size);
  // Blur of about two thirds of a cell either way: past what the edges' steps survive.
  if (blur == Blur::kDefocus) cv::GaussianBlur(s.grey, s.grey, cv::Size(), 2.5 * scale);
  else cv::filter2D(s.grey, s.grey, -1, yolov8_test::streak(7.0, 30.0), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  yolov8_test::add_noise(&s.grey, 3.0, 1);
  const std::array<cv::Point2d, 4> start = yolov8_test::as_refined(s.corners);
  const yolotag::apriltag::TagImage tag = yolotag::apriltag::family_tag_image("tag36h11", 211);
  yv::TemplateFit fit;
  for (auto _ : state) {
    fit = yv::fit_tag_template(s.grey, start, tag);
    benchmark::DoNotOptimize(fit);
  }
  double worst = 0;
  for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, cv::norm(fit.corners[i] - s.corners[i]));
  state.counters["ok"] = fit.ok ? 1 : 0;
  state.counters["iterations"] = fit.iterations;
  state.counters["corner_err_px"] = worst;
}

}  // namespace

// (blur, scale %): ~31 px markers defocused and streaked; ~80 px defocused (its streak stays
// 7 px, less than a cell there).
BENCHMARK(BM_TemplateFit)->Args({0, 100})->Args({1, 100})->Args({0, 250})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

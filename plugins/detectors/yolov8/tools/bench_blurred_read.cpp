// bench_blurred_read: the cost of the blurred read (apriltag::BlurredCodeReader) on markers
// rendered exactly (tests/rendered_tag.hpp) and blurred past what the soft read survives
// (Gaussian sigma 0.6 of a cell): one fit over the three blurs (what a refused candidate pays
// at most), the first guess under one blur, an accepted read with its rival-family guard, and the
// detector's whole chain (read_blurred_marker: guess, template fit, read through the fitted
// corners). Families tag36h11 (587 codes) and tagStandard41h12 (2,115 codes); markers ~40 px and
// ~120 px (read at 32 px across). Counter ok: the read's outcome, so a faster read that stops
// reading shows.
//
//   build/bin/bench_blurred_read [--benchmark_repetitions=5]
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "blurred_marker.hpp"
#include "rendered_tag.hpp"
#include "yolotag/apriltag/blurred_code_reader.hpp"

namespace {

namespace ya = yolotag::apriltag;
namespace yv = yolotag::yolov8;

const std::vector<std::string> kFamilies = {"tag36h11", "tag25h9", "tagStandard41h12", "tag16h5"};
enum class Step { kFit, kGuess, kRead, kChain };

struct Marker {
  yolov8_test::Scene scene;
  std::string family;
};

Marker blurred_marker(int family_index, double side) {
  const std::string family = family_index == 0 ? "tag36h11" : "tagStandard41h12";
  const int id = family_index == 0 ? 301 : 1777;
  const double scale = side / 40.0, h = side / 2;
  const cv::Size size(static_cast<int>(200 * scale), static_cast<int>(160 * scale));
  const cv::Point2d c(size.width / 2.0 + 0.3, size.height / 2.0 + 0.6);
  const double a = 0.3;
  std::array<cv::Point2d, 4> q;
  const cv::Point2d sq[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (std::size_t i = 0; i < 4; ++i) {
    const cv::Point2d p(sq[i].x, sq[i].y * 0.85);
    q[i] = c + cv::Point2d(std::cos(a) * p.x - std::sin(a) * p.y, std::sin(a) * p.x + std::cos(a) * p.y);
  }
  Marker m{yolov8_test::render(family, id, q, size), family};
  const double cell = side / (family_index == 0 ? 8.0 : 5.0);
  cv::GaussianBlur(m.scene.grey, m.scene.grey, cv::Size(), 0.6 * cell, 0.6 * cell, cv::BORDER_REPLICATE);
  yolov8_test::add_noise(&m.scene.grey, 2.0, 7);
  return m;
}

void BM_BlurredRead(benchmark::State& state) {
  const Step step = static_cast<Step>(state.range(0));
  const Marker m = blurred_marker(static_cast<int>(state.range(1)), static_cast<double>(state.range(2)));
  const ya::BlurredCodeReader reader(m.family, kFamilies);
  const ya::BlurredLimits limits = ya::BlurredCodeReader::default_limits(m.family).value();
  bool ok = false;
  for (auto _ : state) {
    switch (step) {
      case Step::kFit: ok = reader.fit(m.scene.grey, m.scene.corners).id >= 0; break;
      case Step::kGuess: ok = reader.guess(m.scene.grey, m.scene.corners).id >= 0; break;
      case Step::kRead:
        ok = reader.read(m.scene.grey, m.scene.corners, limits, ya::BlurredGuards::kRivalsOnly).ok;
        break;
      case Step::kChain: ok = yv::read_blurred_marker(m.scene.grey, m.scene.corners, reader, limits).has_value(); break;
    }
    benchmark::DoNotOptimize(ok);
  }
  state.counters["ok"] = ok ? 1 : 0;
}

}  // namespace

// (step, family: 0 tag36h11 / 1 tagStandard41h12, side px)
BENCHMARK(BM_BlurredRead)
    ->Args({0, 0, 40})->Args({1, 0, 40})->Args({2, 0, 40})->Args({3, 0, 40})
    ->Args({0, 0, 120})->Args({3, 0, 120})
    ->Args({0, 1, 40})->Args({3, 1, 40})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

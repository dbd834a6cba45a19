// Discrete Fréchet on 100,000-point trajectories within a memory bound. This executable
// replaces the global operator new to count every heap byte, so the bound is exact: the
// distance may allocate one row over the shorter sequence (8 bytes a point) and nothing that
// grows with the product n m.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>

#include "test_util.hpp"
#include "yolotag_eval/curve_distance.hpp"

namespace {
std::atomic<std::size_t> g_current{0}, g_peak{0};
constexpr std::size_t kHeader = 16;  // keeps the payload 16-byte aligned
}  // namespace

void* operator new(std::size_t size) {
  void* p = std::malloc(size + kHeader);
  if (!p) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = size;
  const std::size_t now = g_current += size;
  std::size_t peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
  return static_cast<char*>(p) + kHeader;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  char* base = static_cast<char*>(p) - kHeader;
  g_current -= *reinterpret_cast<std::size_t*>(base);
  std::free(base);
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }

using namespace yolotag::eval;

namespace {

// Peak heap bytes the call adds on top of what was live before it.
template <class F>
std::size_t peak_extra_bytes(F&& f, double& seconds) {
  const std::size_t before = g_current.load();
  g_peak = before;
  const auto t0 = std::chrono::steady_clock::now();
  f();
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return g_peak.load() - before;
}

std::vector<Eigen::Vector3d> positions(std::size_t n, double noise, unsigned seed) {
  return synth::eight(n, 0.0, noise, seed).valid_positions();
}

}  // namespace

TEST(FrechetMemory, HundredThousandPointsBothSides) {
  // Two noisy 100,000-point eights: a full table would be 10^10 cells (80 GB).
  const auto a = positions(100000, 0.01, 1), b = positions(100000, 0.01, 2);
  double d = 0, s = 0;
  const std::size_t extra = peak_extra_bytes([&] { d = discrete_frechet(a, b); }, s);
  std::printf("100k x 100k: %.4f m in %.2f s, %zu heap bytes\n", d, s, extra);
  EXPECT_LE(extra, 8 * b.size() + 4096);
  EXPECT_GT(d, 0.02);  // two independent noise draws of sd 0.01 per axis
  EXPECT_LT(d, 0.15);
}

TEST(FrechetMemory, PlainProgrammeRowIsOverTheShorterSequence) {
  // The plain recurrence visits all n m cells: 100,000 x 1,500 = 1.5e8.
  const auto a = positions(100000, 0.01, 3), b = positions(1500, 0.0, 4);
  double d_plain = 0, d = 0, s = 0;
  std::size_t extra = peak_extra_bytes([&] { d_plain = discrete_frechet_plain(a, b); }, s);
  std::printf("100k x 1.5k plain: %.4f m in %.2f s, %zu heap bytes\n", d_plain, s, extra);
  EXPECT_LE(extra, 8 * b.size() + 4096);
  extra = peak_extra_bytes([&] { d = discrete_frechet(b, a); }, s);  // argument order swapped
  EXPECT_LE(extra, 8 * b.size() + 4096);
  EXPECT_DOUBLE_EQ(d, d_plain);
}

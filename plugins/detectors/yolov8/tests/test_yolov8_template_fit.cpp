// The template fit of a blurred marker's corners (src/template_fit.hpp) on markers rendered
// exactly (area-sampled from 8x supersampling, so the true corners are known to well under
// 0.01 px), blurred past what their cells' edges survive, starting from corners as the edge
// refinement leaves them on such markers (the quad ~2 % too large, shifted).
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "template_fit.hpp"
#include "yolotag/apriltag/tag_image.hpp"

namespace yv = yolotag::yolov8;
namespace ya = yolotag::apriltag;

namespace {

struct Scene {
  cv::Mat grey;
  std::array<cv::Point2d, 4> corners;  // true, tag order, OpenCV pixels
};

// The tag `id` of `family` with its square's corners at `corners` on a grey 0.55 background.
Scene render(const std::string& family, int id, const std::array<cv::Point2d, 4>& corners, cv::Size size = {160, 120}) {
  const ya::TagImage tag = ya::family_tag_image(family, id);
  constexpr int kCellPx = 32, kSuper = 8;
  cv::Mat src;
  cv::resize(tag.cells, src, cv::Size(), kCellPx, kCellPx, cv::INTER_NEAREST);
  // Cell coordinates (edges at integers) -> small-image pixels, through the square's corners.
  const float bs = static_cast<float>(tag.border_start), wb = static_cast<float>(tag.width_at_border);
  const cv::Point2f sq[4] = {{bs, bs}, {bs + wb, bs}, {bs + wb, bs + wb}, {bs, bs + wb}};
  cv::Point2f dst[4];
  for (int i = 0; i < 4; ++i) dst[i] = cv::Point2f(static_cast<float>(corners[i].x), static_cast<float>(corners[i].y));
  const cv::Matx33d cells_to_small(cv::getPerspectiveTransform(sq, dst));
  // Source pixel s -> cell (s + 0.5) / kCellPx; small pixel x -> big kSuper x + (kSuper - 1) / 2.
  const cv::Matx33d src_to_cells(1.0 / kCellPx, 0, 0.5 / kCellPx, 0, 1.0 / kCellPx, 0.5 / kCellPx, 0, 0, 1);
  const cv::Matx33d small_to_big(kSuper, 0, (kSuper - 1) / 2.0, 0, kSuper, (kSuper - 1) / 2.0, 0, 0, 1);
  cv::Mat big;
  cv::warpPerspective(src, big, cv::Mat(small_to_big * cells_to_small * src_to_cells),
                      cv::Size(size.width * kSuper, size.height * kSuper), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                      cv::Scalar(140));
  Scene s;
  cv::resize(big, s.grey, size, 0, 0, cv::INTER_AREA);
  s.corners = corners;
  return s;
}

// Corners as the edge refinement leaves them on blurred markers: 2 % too large, 0.3 px off.
std::array<cv::Point2d, 4> as_refined(const std::array<cv::Point2d, 4>& c) {
  const cv::Point2d centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
  std::array<cv::Point2d, 4> out;
  for (std::size_t i = 0; i < 4; ++i) out[i] = centre + (c[i] - centre) * 1.02 + cv::Point2d(0.3, -0.2);
  return out;
}

double worst_error(const std::array<cv::Point2d, 4>& a, const std::array<cv::Point2d, 4>& b) {
  double w = 0;
  for (std::size_t i = 0; i < 4; ++i) w = std::max(w, cv::norm(a[i] - b[i]));
  return w;
}

void add_noise(cv::Mat* grey, double sigma, unsigned seed) {
  cv::Mat n(grey->size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0, sigma);
  cv::Mat f;
  grey->convertTo(f, CV_32F);
  f += n;
  f.convertTo(*grey, CV_8U);
}

// A motion streak of `length` px at `deg` (centred, bilinear-splatted, unit sum), 15x15.
cv::Mat streak(double length, double deg) {
  cv::Mat k = cv::Mat::zeros(15, 15, CV_32F);
  const double a = deg * M_PI / 180;
  for (int i = 0; i <= 64; ++i) {
    const double t = (i / 64.0 - 0.5) * length, x = 7 + t * std::cos(a), y = 7 - t * std::sin(a);
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    k.at<float>(y0, x0) += (1 - fx) * (1 - fy);
    k.at<float>(y0, x0 + 1) += fx * (1 - fy);
    k.at<float>(y0 + 1, x0) += (1 - fx) * fy;
    k.at<float>(y0 + 1, x0 + 1) += fx * fy;
  }
  return k / cv::sum(k)[0];
}

const std::array<cv::Point2d, 4> kTilted = {cv::Point2d(62.3, 44.1), cv::Point2d(93.8, 47.6), cv::Point2d(90.2, 78.9),
                                            cv::Point2d(59.4, 75.2)};

TEST(TemplateFit, PlacesTheCornersOfADefocusedMarker) {
  Scene s = render("tag36h11", 211, kTilted);
  cv::GaussianBlur(s.grey, s.grey, cv::Size(), 2.5);
  add_noise(&s.grey, 3.0, 1);
  const std::array<cv::Point2d, 4> start = as_refined(s.corners);
  const yv::TemplateFit fit = yv::fit_tag_template(s.grey, start, ya::family_tag_image("tag36h11", 211));
  ASSERT_TRUE(fit.ok) << "explained " << fit.explained << " sigma " << fit.sigma_px;
  std::printf("defocus 2.5 px: start %.2f px off, fitted %.3f px off, sigma %.2f px, explained %.3f, %d iterations\n",
              worst_error(start, s.corners), worst_error(fit.corners, s.corners), fit.sigma_px, fit.explained,
              fit.iterations);
  EXPECT_LT(worst_error(fit.corners, s.corners), 0.2);
  EXPECT_NEAR(fit.sigma_px, 2.5, 0.5);
}

TEST(TemplateFit, PlacesTheCornersOfAMotionBlurredMarkerWithoutBias) {
  // A 7 px motion streak at 30 deg (two cells of these ~31 px markers): the elliptic blur of the
  // model follows it (an isotropic one left the corners up to 0.5 px off).
  for (const std::string family : {"tag36h11", "tagStandard41h12"}) {
    Scene s = render(family, 9, kTilted);
    cv::filter2D(s.grey, s.grey, -1, streak(7.0, 30.0), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    add_noise(&s.grey, 3.0, 2);
    const std::array<cv::Point2d, 4> start = as_refined(s.corners);
    const yv::TemplateFit fit = yv::fit_tag_template(s.grey, start, ya::family_tag_image(family, 9));
    ASSERT_TRUE(fit.ok) << family << " explained " << fit.explained;
    std::printf("%s, motion 7 px: start %.2f px off, fitted %.3f px off, sigma %.2f / %.2f px\n", family.c_str(),
                worst_error(start, s.corners), worst_error(fit.corners, s.corners), fit.sigma_px, fit.sigma_minor_px);
    EXPECT_LT(worst_error(fit.corners, s.corners), 0.2) << family;
    EXPECT_GT(fit.sigma_px, 2.0 * fit.sigma_minor_px) << family << ": the blur found elongated, as the streak";
  }
}

TEST(TemplateFit, RefusesWhatIsNotThatMarker) {
  const Scene s = render("tag36h11", 211, kTilted);
  cv::Mat blank(s.grey.size(), CV_8UC1, cv::Scalar(140));
  add_noise(&blank, 3.0, 3);
  EXPECT_FALSE(yv::fit_tag_template(blank, s.corners, ya::family_tag_image("tag36h11", 211)).ok) << "blank wall";
  // Partly outside the image: its margin's pixels are not there to fit.
  std::array<cv::Point2d, 4> out = s.corners;
  for (auto& c : out) c.x += 70;
  const yv::TemplateFit cut = yv::fit_tag_template(s.grey, out, ya::family_tag_image("tag36h11", 211));
  EXPECT_FALSE(cut.ok);
  EXPECT_EQ(worst_error(cut.corners, out), 0.0) << "refused: the corners come back as given";
  // Degenerate quads (a point, a line, a huge one): refused, never a crash.
  const ya::TagImage tag = ya::family_tag_image("tag36h11", 211);
  const cv::Point2d p0(80, 60);
  EXPECT_FALSE(yv::fit_tag_template(s.grey, {p0, p0, p0, p0}, tag).ok);
  EXPECT_FALSE(yv::fit_tag_template(s.grey, {p0, p0 + cv::Point2d(10, 0), p0 + cv::Point2d(20, 0), p0 + cv::Point2d(30, 0)}, tag).ok);
  EXPECT_FALSE(yv::fit_tag_template(s.grey, {cv::Point2d(-1e7, -1e7), cv::Point2d(1e7, -1e7), cv::Point2d(1e7, 1e7),
                                             cv::Point2d(-1e7, 1e7)}, tag).ok);
  // Another marker's code over this one: the template explains far less of it.
  const yv::TemplateFit other = yv::fit_tag_template(s.grey, s.corners, ya::family_tag_image("tag36h11", 5));
  const yv::TemplateFit right = yv::fit_tag_template(s.grey, s.corners, ya::family_tag_image("tag36h11", 211));
  ASSERT_TRUE(right.ok);
  EXPECT_GT(right.explained, 0.95);
  EXPECT_LT(other.explained, right.explained - 0.2);
}

}  // namespace

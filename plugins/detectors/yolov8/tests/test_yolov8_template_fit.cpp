// The template fit of a blurred marker's corners (src/template_fit.hpp) on markers rendered
// exactly (area-sampled from 8x supersampling, so the true corners are known to well under
// 0.01 px), blurred past what their cells' edges survive, starting from corners as the edge
// refinement leaves them on such markers (the quad ~2 % too large, shifted).
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "rendered_tag.hpp"
#include "template_fit.hpp"
#include "yolotag/apriltag/tag_image.hpp"

namespace yv = yolotag::yolov8;
namespace ya = yolotag::apriltag;

namespace {

using yolov8_test::Scene;
using yolov8_test::as_refined;
using yolov8_test::add_noise;
using yolov8_test::render;
using yolov8_test::streak;

double worst_error(const std::array<cv::Point2d, 4>& a, const std::array<cv::Point2d, 4>& b) {
  double w = 0;
  for (std::size_t i = 0; i < 4; ++i) w = std::max(w, cv::norm(a[i] - b[i]));
  return w;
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

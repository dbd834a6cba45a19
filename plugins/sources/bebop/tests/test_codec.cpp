// libavcodec round trip: the simulator's encoder and the source's decoder, through the RTP
// packetiser and depacketiser, keep the picture (PSNR) and start at an IDR with SPS/PPS.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "bebop/codec/h264.hpp"
#include "bebop/protocol/rtp.hpp"

using namespace bebop;

namespace {
cv::Mat test_image(int k) {
  cv::Mat m(480, 856, CV_8UC3);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(x / 4, y / 2, (x + y + 3 * k) / 6);
  cv::rectangle(m, cv::Rect(100 + 4 * k, 100, 120, 120), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::rectangle(m, cv::Rect(130 + 4 * k, 130, 60, 60), cv::Scalar(255, 255, 255), cv::FILLED);
  return m;
}
bool has_nal(const std::vector<std::uint8_t>& au, int type) {
  for (const auto& [p, n] : proto::split_annexb(au.data(), au.size()))
    if ((p[0] & 0x1f) == type) return true;
  return false;
}
}  // namespace

TEST(H264, EncodeRtpDecodeKeepsThePicture) {
  codec::EncoderOptions eo;
  eo.idr_interval = 10;
  codec::H264Encoder enc(eo);
  codec::H264Decoder dec;
  proto::RtpPacketizer pk(42, 1500);
  proto::RtpDepacketizer dp;
  int decoded = 0;
  for (int k = 0; k < 25; ++k) {
    const cv::Mat img = test_image(k);
    const auto au = enc.encode(img);
    ASSERT_FALSE(au.empty());
    if (k % 10 == 0) {
      EXPECT_TRUE(has_nal(au, 7) && has_nal(au, 8) && has_nal(au, 5)) << "frame " << k << " lacks SPS/PPS/IDR";
    } else {
      EXPECT_FALSE(has_nal(au, 5)) << k;
    }
    std::vector<proto::AccessUnit> units;
    for (const auto& p : pk.packetize(au.data(), au.size(), 3000u * k)) dp.push(p.data(), p.size(), &units);
    ASSERT_EQ(units.size(), 1u) << k;
    cv::Mat out;
    ASSERT_TRUE(dec.decode(units[0].annexb.data(), units[0].annexb.size(), true, &out)) << k;
    ++decoded;
    EXPECT_GT(codec::psnr(out, img), 30.0) << k;
  }
  EXPECT_EQ(decoded, 25);
  EXPECT_EQ(dec.errors(), 0u);
}

TEST(H264, GreyOutputIsTheLumaPlane) {
  codec::H264Encoder enc(codec::EncoderOptions{});
  codec::H264Decoder dec;
  const cv::Mat img = test_image(0);
  const auto au = enc.encode(img);
  cv::Mat grey, ref;
  ASSERT_TRUE(dec.decode(au.data(), au.size(), false, &grey));
  ASSERT_EQ(grey.type(), CV_8UC1);
  cv::cvtColor(img, ref, cv::COLOR_BGR2GRAY);
  EXPECT_GT(codec::psnr(grey, ref), 30.0);
}

#pragma once
// H.264 through FFmpeg's libavcodec: the simulator's encoder (libx264, low latency, SPS/PPS
// in band before every IDR) and the source's decoder (one decoded picture per access unit).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace bebop::codec {

struct EncoderOptions {
  int width = 856, height = 480;
  double fps = 30.0;
  int idr_interval = 30;   // frames between IDRs (the stream recovers from loss at each one)
  int bitrate_kbps = 0;    // 0: constant quality (crf) instead
  int crf = 20;
  std::string preset = "ultrafast";
  int threads = 1;
};

class H264Encoder {
 public:
  // Throws std::runtime_error naming the missing encoder or the refused option.
  explicit H264Encoder(const EncoderOptions& options);
  ~H264Encoder();
  H264Encoder(const H264Encoder&) = delete;
  H264Encoder& operator=(const H264Encoder&) = delete;
  // One frame (BGR CV_8UC3 or grey CV_8UC1, the configured size) -> one access unit, Annex B.
  std::vector<std::uint8_t> encode(const cv::Mat& image, bool force_idr = false);
  const std::string& encoder_name() const { return name_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string name_;
};

class H264Decoder {
 public:
  explicit H264Decoder(int threads = 1);
  ~H264Decoder();
  H264Decoder(const H264Decoder&) = delete;
  H264Decoder& operator=(const H264Decoder&) = delete;
  // One access unit (Annex B) -> its picture, BGR (color) or the luma plane (grey). False
  // when the decoder has no picture for it (errors are counted, the stream goes on).
  bool decode(const std::uint8_t* data, std::size_t size, bool color, cv::Mat* out);
  std::uint64_t errors() const { return errors_; }
  void reset();  // after a reconnect

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int threads_;
  std::uint64_t errors_ = 0;
};

// Peak signal-to-noise ratio (8-bit) of two images of equal size and type.
double psnr(const cv::Mat& a, const cv::Mat& b);

}  // namespace bebop::codec

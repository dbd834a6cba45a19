#pragma once
// The image as the camera's processing sees it after the optics: a luma plane and, for colour,
// two chroma planes at half resolution each way (YCbCr 4:2:0, what the Bebop2's H.264 stream
// and a JPEG carry). Motion blur, exposure, noise and compression work on these planes:
// a grey frame needs only the luma plane, and a colour frame 1.5 samples per pixel instead of 3.
//
// The planes are allocated with their width and height rounded up to 16 luma (8 chroma)
// samples, because the JPEG codec's raw-data interface reads and writes whole 8x8 blocks.

#include <opencv2/core/mat.hpp>

namespace yolotag::sim {

// How a plane's 8-bit code maps to the signal the sensor model acts on:
// code = offset + scale * signal, signal in grey levels of the 8-bit BGR image (for chroma,
// signed: 0 = no colour). [lo, hi] is the code range of the signal's range (black to white),
// where a sensor clips.
struct PlaneCoding {
  float offset = 0.f;
  float scale = 1.f;
  float lo = 0.f, hi = 255.f;
};

class PlanarImage {
 public:
  // Full-range luma from BT.601 weights (cv::COLOR_BGR2GRAY), nothing else: a grey frame.
  static PlanarImage grey_from_bgr(const cv::Mat& bgr);
  // Luma and 4:2:0 chroma (OpenCV's COLOR_BGR2YUV_I420 arithmetic, bt601.hpp: BT.601, limited
  // range). Odd sizes are padded by repeating the last row/column.
  static PlanarImage yuv420_from_bgr(const cv::Mat& bgr);

  // Copies share the planes (like cv::Mat); clone() copies them.
  PlanarImage clone() const;

  bool has_chroma() const { return !chroma_[0].empty(); }
  int plane_count() const { return has_chroma() ? 3 : 1; }
  // Plane 0 is luma (image size); 1 and 2 are Cb and Cr ((w+1)/2 x (h+1)/2). Views into the
  // padded buffers, whose rows may be read and written up to padded_plane(i).cols.
  cv::Mat& plane(int i) { return i == 0 ? luma_ : chroma_[i - 1]; }
  const cv::Mat& plane(int i) const { return i == 0 ? luma_ : chroma_[i - 1]; }
  const cv::Mat& padded_plane(int i) const { return i == 0 ? luma_buf_ : chroma_buf_[i - 1]; }
  cv::Mat& padded_plane(int i) { return i == 0 ? luma_buf_ : chroma_buf_[i - 1]; }
  // Luma samples per sample of plane i along each axis (1 or 2).
  int subsampling(int i) const { return i == 0 ? 1 : 2; }
  PlaneCoding coding(int i) const;

  int width() const { return luma_.cols; }
  int height() const { return luma_.rows; }

  // Back to what a pipeline consumes: the luma plane as CV_8UC1, or BGR (CV_8UC3) of the
  // image size.
  cv::Mat to_grey() const;
  cv::Mat to_bgr() const;

 private:
  void allocate(int width, int height, bool chroma);
  cv::Mat luma_buf_, chroma_buf_[2];
  cv::Mat luma_, chroma_[2];
  bool limited_range_ = false;
};

}  // namespace yolotag::sim

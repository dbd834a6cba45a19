#include "yolotag/ros1/image_convert.hpp"

#include <cstring>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace yolotag::ros1 {

cv::Mat image_from_msg(const sensor_msgs::Image& msg) {
  int channels = 0;
  if (msg.encoding == "mono8") {
    channels = 1;
  } else if (msg.encoding == "bgr8" || msg.encoding == "rgb8") {
    channels = 3;
  } else {
    throw std::invalid_argument("image encoding '" + msg.encoding +
                                "' is not supported (mono8, bgr8, rgb8)");
  }
  const std::size_t row_bytes = static_cast<std::size_t>(msg.width) * channels;
  if (msg.width == 0 || msg.height == 0) throw std::invalid_argument("image is empty (0 pixels)");
  if (msg.step < row_bytes) {
    throw std::invalid_argument("image step " + std::to_string(msg.step) + " < width * channels " +
                                std::to_string(row_bytes));
  }
  if (msg.data.size() < static_cast<std::size_t>(msg.step) * msg.height) {
    throw std::invalid_argument("image data holds " + std::to_string(msg.data.size()) +
                                " bytes, step * height needs " +
                                std::to_string(static_cast<std::size_t>(msg.step) * msg.height));
  }
  // A view on the message's bytes (rows may be padded), then an owning copy.
  const cv::Mat view(static_cast<int>(msg.height), static_cast<int>(msg.width),
                     channels == 1 ? CV_8UC1 : CV_8UC3,
                     const_cast<std::uint8_t*>(msg.data.data()), msg.step);
  cv::Mat out;
  if (msg.encoding == "rgb8") {
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  } else {
    out = view.clone();
  }
  return out;
}

cv::Mat image_from_compressed(const sensor_msgs::CompressedImage& msg) {
  // image_transport writes "<original enc>; <jpeg|png> compressed <compressed enc>"; older
  // drivers write just "jpeg" or "png".
  const std::string& f = msg.format;
  const bool jpeg = f.find("jpeg") != std::string::npos || f.find("jpg") != std::string::npos;
  const bool png = f.find("png") != std::string::npos;
  if ((!jpeg && !png) || f.find("compressedDepth") != std::string::npos) {
    throw std::invalid_argument("compressed image format '" + f +
                                "' is not supported (jpeg, png)");
  }
  cv::Mat decoded = cv::imdecode(msg.data, cv::IMREAD_UNCHANGED);
  if (decoded.empty()) {
    throw std::invalid_argument("compressed image (" + f + ", " + std::to_string(msg.data.size()) +
                                " bytes) does not decode");
  }
  if (decoded.depth() != CV_8U) {
    throw std::invalid_argument("compressed image (" + f + ") has " +
                                std::to_string(8 * decoded.elemSize1()) +
                                "-bit samples; only 8-bit images are supported");
  }
  cv::Mat out;
  switch (decoded.channels()) {
    case 1: out = decoded; break;
    case 3:
      // The codec stored the bytes in the compressed encoding's order; OpenCV read them as
      // BGR. Only "compressed rgb8" needs a swap.
      if (f.find("compressed rgb8") != std::string::npos) {
        cv::cvtColor(decoded, out, cv::COLOR_RGB2BGR);
      } else {
        out = decoded;
      }
      break;
    case 4: cv::cvtColor(decoded, out, cv::COLOR_BGRA2BGR); break;
    default:
      throw std::invalid_argument("compressed image has " + std::to_string(decoded.channels()) +
                                  " channels");
  }
  return out;
}

sensor_msgs::Image to_image_msg(const cv::Mat& image) {
  sensor_msgs::Image msg;
  if (image.type() == CV_8UC1) {
    msg.encoding = "mono8";
  } else if (image.type() == CV_8UC3) {
    msg.encoding = "bgr8";
  } else {
    throw std::invalid_argument("image type " + std::to_string(image.type()) +
                                " is neither CV_8UC1 nor CV_8UC3");
  }
  msg.width = static_cast<std::uint32_t>(image.cols);
  msg.height = static_cast<std::uint32_t>(image.rows);
  msg.is_bigendian = 0;
  msg.step = static_cast<std::uint32_t>(image.cols * image.elemSize());
  msg.data.resize(static_cast<std::size_t>(msg.step) * msg.height);
  for (int r = 0; r < image.rows; ++r) {
    std::memcpy(msg.data.data() + static_cast<std::size_t>(r) * msg.step, image.ptr(r), msg.step);
  }
  return msg;
}

sensor_msgs::CompressedImage to_png_msg(const cv::Mat& image) {
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3) {
    throw std::invalid_argument("image type " + std::to_string(image.type()) +
                                " is neither CV_8UC1 nor CV_8UC3");
  }
  sensor_msgs::CompressedImage msg;
  const std::string enc = image.channels() == 1 ? "mono8" : "bgr8";
  msg.format = enc + "; png compressed " + enc;
  // Level 1: PNG is lossless at every level; higher levels only cost time.
  if (!cv::imencode(".png", image, msg.data, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
    throw std::invalid_argument("PNG encoding failed");
  }
  return msg;
}

}  // namespace yolotag::ros1

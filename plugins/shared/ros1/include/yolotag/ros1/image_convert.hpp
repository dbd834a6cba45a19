#pragma once
// sensor_msgs/Image and CompressedImage <-> cv::Mat (the framework's CV_8UC1 gray or
// CV_8UC3 BGR). Written here rather than taken from cv_bridge: the framework needs exactly
// these encodings, a clear message for every other one, and no Boost/OpenCV version
// coupling with another library.

#include <string>

#include <opencv2/core/mat.hpp>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

namespace yolotag::ros1 {

// mono8 -> CV_8UC1; bgr8 -> CV_8UC3; rgb8 -> CV_8UC3 converted to BGR. The returned Mat owns
// its pixels. Throws std::invalid_argument naming the encoding or the size mismatch.
cv::Mat image_from_msg(const sensor_msgs::Image& msg);

// format "jpeg", "png" or image_transport's "<enc>; jpeg compressed <enc>". Throws
// std::invalid_argument for other formats or undecodable data.
cv::Mat image_from_compressed(const sensor_msgs::CompressedImage& msg);

// CV_8UC1 -> mono8, CV_8UC3 -> bgr8 (header left for the caller). Throws
// std::invalid_argument for other Mat types.
sensor_msgs::Image to_image_msg(const cv::Mat& image);

// Lossless PNG in image_transport's format string ("bgr8; png compressed bgr8").
sensor_msgs::CompressedImage to_png_msg(const cv::Mat& image);

}  // namespace yolotag::ros1

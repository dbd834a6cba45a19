#include "bebop/codec/h264.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <opencv2/core.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace bebop::codec {
namespace {
std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}
}  // namespace

struct H264Encoder::Impl {
  AVCodecContext* ctx = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* pkt = nullptr;
  SwsContext* sws = nullptr;
  std::int64_t pts = 0;
  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&pkt);
    av_frame_free(&frame);
    avcodec_free_context(&ctx);
  }
};

H264Encoder::H264Encoder(const EncoderOptions& o) : impl_(std::make_unique<Impl>()) {
  av_log_set_level(AV_LOG_ERROR);  // x264 prints its settings at info level
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) throw std::runtime_error("libavcodec has no libx264 encoder (check `ffmpeg -encoders`)");
  name_ = codec->name;
  Impl& m = *impl_;
  m.ctx = avcodec_alloc_context3(codec);
  m.ctx->width = o.width;
  m.ctx->height = o.height;
  m.ctx->pix_fmt = AV_PIX_FMT_YUV420P;
  m.ctx->time_base = AVRational{1, 90000};
  m.ctx->framerate = AVRational{static_cast<int>(std::lround(o.fps * 1000)), 1000};
  m.ctx->gop_size = o.idr_interval;
  m.ctx->max_b_frames = 0;  // no reordering: a frame leaves the encoder at once
  m.ctx->thread_count = o.threads;
  if (o.bitrate_kbps > 0) {
    m.ctx->bit_rate = static_cast<std::int64_t>(o.bitrate_kbps) * 1000;
    m.ctx->rc_max_rate = m.ctx->bit_rate;
    m.ctx->rc_buffer_size = static_cast<int>(m.ctx->bit_rate / 2);
  }
  av_opt_set(m.ctx->priv_data, "preset", o.preset.c_str(), 0);
  av_opt_set(m.ctx->priv_data, "tune", "zerolatency", 0);
  av_opt_set(m.ctx->priv_data, "profile", "baseline", 0);  // the Bebop2 streams baseline-like
  av_opt_set_int(m.ctx->priv_data, "forced-idr", 1, 0);
  if (o.bitrate_kbps <= 0) av_opt_set_double(m.ctx->priv_data, "crf", o.crf, 0);
  // SPS/PPS in band before every IDR (no global header), the keyframes closed IDRs.
  av_opt_set(m.ctx->priv_data, "x264-params", "repeat-headers=1:open-gop=0:scenecut=0", 0);
  if (const int r = avcodec_open2(m.ctx, codec, nullptr); r < 0)
    throw std::runtime_error("cannot open the libx264 encoder (" + std::to_string(o.width) + "x" +
                             std::to_string(o.height) + "): " + av_error(r));
  m.frame = av_frame_alloc();
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = o.width;
  m.frame->height = o.height;
  if (av_frame_get_buffer(m.frame, 0) < 0) throw std::runtime_error("cannot allocate an encoder frame");
  m.pkt = av_packet_alloc();
}

H264Encoder::~H264Encoder() = default;

std::vector<std::uint8_t> H264Encoder::encode(const cv::Mat& image, bool force_idr) {
  Impl& m = *impl_;
  if (image.cols != m.ctx->width || image.rows != m.ctx->height || (image.type() != CV_8UC3 && image.type() != CV_8UC1))
    throw std::invalid_argument("H264Encoder: expected a " + std::to_string(m.ctx->width) + "x" +
                                std::to_string(m.ctx->height) + " BGR or grey image");
  av_frame_make_writable(m.frame);
  const AVPixelFormat src_fmt = image.type() == CV_8UC3 ? AV_PIX_FMT_BGR24 : AV_PIX_FMT_GRAY8;
  m.sws = sws_getCachedContext(m.sws, image.cols, image.rows, src_fmt, m.ctx->width, m.ctx->height,
                               AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  const std::uint8_t* src[1] = {image.data};
  const int stride[1] = {static_cast<int>(image.step[0])};
  sws_scale(m.sws, src, stride, 0, image.rows, m.frame->data, m.frame->linesize);
  m.frame->pts = m.pts++;
  m.frame->pict_type = force_idr ? AV_PICTURE_TYPE_I : AV_PICTURE_TYPE_NONE;
  if (const int r = avcodec_send_frame(m.ctx, m.frame); r < 0)
    throw std::runtime_error("H.264 encode failed: " + av_error(r));
  std::vector<std::uint8_t> out;
  while (avcodec_receive_packet(m.ctx, m.pkt) == 0) {
    out.insert(out.end(), m.pkt->data, m.pkt->data + m.pkt->size);
    av_packet_unref(m.pkt);
  }
  return out;
}

struct H264Decoder::Impl {
  AVCodecContext* ctx = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* pkt = nullptr;
  SwsContext* sws = nullptr;
  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&pkt);
    av_frame_free(&frame);
    avcodec_free_context(&ctx);
  }
};

H264Decoder::H264Decoder(int threads) : threads_(threads) { reset(); }
H264Decoder::~H264Decoder() = default;

void H264Decoder::reset() {
  auto m = std::make_unique<Impl>();
  const AVCodec* codec = avcodec_find_decoder(AV_CODEC_ID_H264);
  if (!codec) throw std::runtime_error("libavcodec has no H.264 decoder");
  m->ctx = avcodec_alloc_context3(codec);
  m->ctx->thread_count = threads_;
  m->ctx->thread_type = FF_THREAD_SLICE;  // frame threads would delay each picture
  m->ctx->flags |= AV_CODEC_FLAG_LOW_DELAY;
  if (const int r = avcodec_open2(m->ctx, codec, nullptr); r < 0)
    throw std::runtime_error("cannot open the H.264 decoder: " + av_error(r));
  m->frame = av_frame_alloc();
  m->pkt = av_packet_alloc();
  impl_ = std::move(m);
}

bool H264Decoder::decode(const std::uint8_t* data, std::size_t size, bool color, cv::Mat* out) {
  Impl& m = *impl_;
  m.pkt->data = const_cast<std::uint8_t*>(data);
  m.pkt->size = static_cast<int>(size);
  if (avcodec_send_packet(m.ctx, m.pkt) < 0) {
    ++errors_;
    return false;
  }
  bool got = false;
  while (avcodec_receive_frame(m.ctx, m.frame) == 0) {
    const int w = m.frame->width, h = m.frame->height;
    if (m.frame->decode_error_flags) ++errors_;
    if (!color) {
      // The luma plane is the grey image: only its range changes (limited 16..235 in the
      // stream, full 0..255 like OpenCV's BGR2GRAY).
      static const cv::Mat lut = [] {
        cv::Mat l(1, 256, CV_8U);
        for (int i = 0; i < 256; ++i) l.at<std::uint8_t>(i) = cv::saturate_cast<std::uint8_t>((i - 16) * 255.0 / 219.0);
        return l;
      }();
      const cv::Mat y(h, w, CV_8UC1, m.frame->data[0], static_cast<std::size_t>(m.frame->linesize[0]));
      cv::LUT(y, lut, *out);
    } else {
      // swscale's SIMD may write a few bytes past the last row: give it a spare row.
      cv::Mat padded(h + 1, w, CV_8UC3);
      *out = padded.rowRange(0, h);
      m.sws = sws_getCachedContext(m.sws, w, h, static_cast<AVPixelFormat>(m.frame->format), w, h, AV_PIX_FMT_BGR24,
                                   SWS_BILINEAR, nullptr, nullptr, nullptr);
      std::uint8_t* dst[1] = {out->data};
      const int stride[1] = {static_cast<int>(out->step[0])};
      sws_scale(m.sws, m.frame->data, m.frame->linesize, 0, h, dst, stride);
    }
    av_frame_unref(m.frame);
    got = true;
  }
  return got;
}

double psnr(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) throw std::invalid_argument("psnr: images differ in size or type");
  const double n = cv::norm(a, b, cv::NORM_L2SQR) / (static_cast<double>(a.total()) * a.channels());
  return n <= 0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / n);
}

}  // namespace bebop::codec

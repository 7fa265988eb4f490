#include "libav.h"

#include <dlfcn.h>

#include <cmath>
#include <cstring>
#include <type_traits>

#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {
namespace klv {

namespace {

void* load(const std::string& name, std::string& error) {
  void* lib = ::dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib && error.empty()) {
    const char* why = ::dlerror();
    error = "MPEG-TS needs " + name + " (Debian's libavformat" + std::to_string(LIBAVFORMAT_VERSION_MAJOR) +
            ", libswscale" + std::to_string(LIBSWSCALE_VERSION_MAJOR) + "): " + (why ? why : "not found");
  }
  return lib;
}

}  // namespace

const LibAv& LibAv::get() {
  static const LibAv lib(false);
  if (!lib.error_.empty()) throw InputError(lib.error_);
  return lib;
}

const LibAv& LibAv::withVideo() {
  static const LibAv lib(true);
  if (!lib.error_.empty()) throw InputError(lib.error_);
  return lib;
}

LibAv::LibAv(bool video) {
  void* format = load("libavformat.so." + std::to_string(LIBAVFORMAT_VERSION_MAJOR), error_);
  void* codec = load("libavcodec.so." + std::to_string(LIBAVCODEC_VERSION_MAJOR), error_);
  void* util = load("libavutil.so." + std::to_string(LIBAVUTIL_VERSION_MAJOR), error_);
  void* scale = video ? load("libswscale.so." + std::to_string(LIBSWSCALE_VERSION_MAJOR), error_) : nullptr;
  if (!error_.empty()) return;
  // What a stream lost, the readers count and say; libav's own line per damaged packet
  // would flood a live console.
  if (auto set_level = reinterpret_cast<decltype(&av_log_set_level)>(::dlsym(util, "av_log_set_level"))) {
    set_level(AV_LOG_FATAL);
  }
  auto bind = [this](void* lib, auto& function, const char* name) {
    function = reinterpret_cast<std::remove_reference_t<decltype(function)>>(::dlsym(lib, name));
    if (!function && error_.empty()) error_ = std::string("libavformat/libavcodec lack ") + name;
  };
  bind(format, open_input, "avformat_open_input");
  bind(format, find_stream_info, "avformat_find_stream_info");
  bind(format, close_input, "avformat_close_input");
  bind(format, read_frame, "av_read_frame");
  bind(format, alloc_output_context2, "avformat_alloc_output_context2");
  bind(format, new_stream, "avformat_new_stream");
  bind(format, io_open, "avio_open");
  bind(format, io_closep, "avio_closep");
  bind(format, write_header, "avformat_write_header");
  bind(format, interleaved_write_frame, "av_interleaved_write_frame");
  bind(format, write_trailer, "av_write_trailer");
  bind(format, free_context, "avformat_free_context");
  bind(codec, packet_alloc, "av_packet_alloc");
  bind(codec, packet_free, "av_packet_free");
  bind(codec, packet_unref, "av_packet_unref");
  bind(codec, new_packet, "av_new_packet");
  if (!video) return;
  bind(codec, find_decoder, "avcodec_find_decoder");
  bind(codec, find_encoder, "avcodec_find_encoder");
  bind(codec, alloc_context, "avcodec_alloc_context3");
  bind(codec, free_codec_context, "avcodec_free_context");
  bind(codec, parameters_to_context, "avcodec_parameters_to_context");
  bind(codec, parameters_from_context, "avcodec_parameters_from_context");
  bind(codec, open_codec, "avcodec_open2");
  bind(codec, send_packet, "avcodec_send_packet");
  bind(codec, receive_frame, "avcodec_receive_frame");
  bind(codec, send_frame, "avcodec_send_frame");
  bind(codec, receive_packet, "avcodec_receive_packet");
  bind(codec, codec_name, "avcodec_get_name");
  bind(util, frame_alloc, "av_frame_alloc");
  bind(util, frame_free, "av_frame_free");
  bind(util, frame_get_buffer, "av_frame_get_buffer");
  bind(util, frame_make_writable, "av_frame_make_writable");
  bind(scale, sws_cached_context, "sws_getCachedContext");
  bind(scale, sws_scale_frame, "sws_scale");
  bind(scale, sws_free, "sws_freeContext");
}

// --- VideoEncoder -------------------------------------------------------------------

namespace {

/// The MPEG-2 frame rate (ISO/IEC 13818-2 Table 6-4) nearest @p hz.
AVRational mpeg2Rate(double hz) {
  static const AVRational rates[] = {{24000, 1001}, {24, 1}, {25, 1}, {30000, 1001}, {30, 1},
                                     {50, 1},       {60000, 1001}, {60, 1}};
  AVRational best = rates[0];
  for (const AVRational& r : rates) {
    if (std::abs(static_cast<double>(r.num) / r.den - hz) < std::abs(static_cast<double>(best.num) / best.den - hz)) {
      best = r;
    }
  }
  return best;
}

}  // namespace

VideoEncoder::VideoEncoder(const LibAv& av, int width, int height, double nominal_hz) : av_(av) {
  const AVCodec* codec = av.find_encoder(AV_CODEC_ID_MPEG2VIDEO);
  if (!codec) throw std::runtime_error("libavcodec has no MPEG-2 video encoder");
  context_ = av.alloc_context(codec);
  frame_ = av.frame_alloc();
  packet_ = av.packet_alloc();
  if (!context_ || !frame_ || !packet_) throw std::runtime_error("MPEG-2 encoder: out of memory");
  const AVRational rate = mpeg2Rate(nominal_hz);
  context_->width = width;
  context_->height = height;
  context_->pix_fmt = AV_PIX_FMT_YUV420P;
  context_->time_base = AVRational{rate.den, rate.num};
  context_->framerate = rate;
  context_->gop_size = 15;
  context_->max_b_frames = 0;
  context_->thread_count = 1;
  context_->flags |= AV_CODEC_FLAG_QSCALE;
  // (the sequence says low_delay: a decoder gives each picture as soon as it has it,
  // not one picture late)
  context_->flags |= AV_CODEC_FLAG_LOW_DELAY;
  context_->global_quality = FF_QP2LAMBDA * 4;
  if (av.open_codec(context_, codec, nullptr) < 0) throw std::runtime_error("the MPEG-2 encoder did not open");
  frame_->format = AV_PIX_FMT_YUV420P;
  frame_->width = width;
  frame_->height = height;
  if (av.frame_get_buffer(frame_, 0) < 0) throw std::runtime_error("MPEG-2 encoder: no picture buffer");
}

VideoEncoder::~VideoEncoder() {
  av_.packet_free(&packet_);
  av_.frame_free(&frame_);
  av_.free_codec_context(&context_);
}

void VideoEncoder::describe(AVStream* stream) const {
  if (av_.parameters_from_context(stream->codecpar, context_) < 0) {
    throw std::runtime_error("the video stream's parameters were not set");
  }
}

void VideoEncoder::send(const std::uint8_t* luma, std::int64_t index) {
  if (!luma) {
    av_.send_frame(context_, nullptr);
    return;
  }
  if (av_.frame_make_writable(frame_) < 0) throw std::runtime_error("MPEG-2 encoder: picture not writable");
  const int w = context_->width, h = context_->height;
  for (int y = 0; y < h; ++y) std::memcpy(frame_->data[0] + y * frame_->linesize[0], luma + y * w, w);
  for (int plane = 1; plane < 3; ++plane) {
    for (int y = 0; y < (h + 1) / 2; ++y) std::memset(frame_->data[plane] + y * frame_->linesize[plane], 128, (w + 1) / 2);
  }
  frame_->pts = index;
  if (av_.send_frame(context_, frame_) < 0) throw std::runtime_error("MPEG-2 encoder refused a picture");
}

AVPacket* VideoEncoder::receive() { return av_.receive_packet(context_, packet_) == 0 ? packet_ : nullptr; }

// --- VideoDecoder -------------------------------------------------------------------

VideoDecoder::VideoDecoder(const LibAv& av, const AVStream* stream) : av_(av), time_base_(stream->time_base) {
  const AVCodec* codec = av.find_decoder(stream->codecpar->codec_id);
  if (!codec) {
    throw InputError(std::string("no decoder for the stream's video (") + av.codec_name(stream->codecpar->codec_id) + ")");
  }
  context_ = av.alloc_context(codec);
  frame_ = av.frame_alloc();
  if (!context_ || !frame_) throw InputError("video decoder: out of memory");
  if (av.parameters_to_context(context_, stream->codecpar) < 0) throw InputError("video decoder: bad stream parameters");
  context_->pkt_timebase = stream->time_base;
  context_->thread_count = 1;
  if (av.open_codec(context_, codec, nullptr) < 0) throw InputError("the video decoder did not open");
}

VideoDecoder::~VideoDecoder() {
  if (sws_) av_.sws_free(sws_);
  av_.frame_free(&frame_);
  av_.free_codec_context(&context_);
}

std::vector<VideoFrame> VideoDecoder::decode(const AVPacket* packet) {  // (null: flush)
  std::vector<VideoFrame> out;
  if (av_.send_packet(context_, packet) < 0) {
    ++refused_;
    return out;
  }
  while (av_.receive_frame(context_, frame_) == 0) {
    const int w = frame_->width, h = frame_->height;
    const std::int64_t pts = frame_->best_effort_timestamp != AV_NOPTS_VALUE ? frame_->best_effort_timestamp : frame_->pts;
    if (w > 0 && h > 0 && pts != AV_NOPTS_VALUE) {
      sws_ = av_.sws_cached_context(sws_, w, h, static_cast<AVPixelFormat>(frame_->format), w, h, AV_PIX_FMT_BGR24,
                                    SWS_POINT, nullptr, nullptr, nullptr);
    }
    if (w <= 0 || h <= 0 || pts == AV_NOPTS_VALUE || !sws_) {
      ++refused_;  // (a picture without a time or a size, or of a pixel format libswscale lacks)
      continue;
    }
    VideoFrame p;
    p.stamp = static_cast<double>(pts) * time_base_.num / time_base_.den;
    p.width = w;
    p.height = h;
    p.damaged = frame_->decode_error_flags != 0 || (frame_->flags & AV_FRAME_FLAG_CORRUPT);
    p.bgr.resize(static_cast<std::size_t>(w) * h * 3);
    std::uint8_t* dst[4] = {p.bgr.data(), nullptr, nullptr, nullptr};
    int stride[4] = {3 * w, 0, 0, 0};
    av_.sws_scale_frame(sws_, frame_->data, frame_->linesize, 0, h, dst, stride);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace klv
}  // namespace sea_target_geolocation

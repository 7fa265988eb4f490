/**
 * @file libav.h
 * @brief libavformat, libavcodec and libswscale for the KLV files (klv.cpp) and their
 * video (klv_video.cpp), loaded when a transport stream is first read or written: linked
 * into every program of the package they would load their ~130 codec libraries at each
 * start (60–90 ms and 27 MB measured here), for the few runs that meet MPEG-TS. The
 * functions are those of the headers these files are compiled with (the sonames follow
 * their major versions). Internal to the io layer.
 */
#pragma once

#include <cstdint>
#include <string>

#include "sea_target_geolocation/io/klv.h"
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

namespace sea_target_geolocation {
namespace klv {

class LibAv {
 public:
  /// The demultiplexer and muxer (throws InputError when they cannot be loaded).
  static const LibAv& get();
  /// The same with the codecs and the pixel-format conversion, for video.
  static const LibAv& withVideo();

  decltype(&avformat_open_input) open_input;
  decltype(&avformat_find_stream_info) find_stream_info;
  decltype(&avformat_close_input) close_input;
  decltype(&av_read_frame) read_frame;
  decltype(&avformat_alloc_output_context2) alloc_output_context2;
  decltype(&avformat_new_stream) new_stream;
  decltype(&avio_open) io_open;
  decltype(&avio_closep) io_closep;
  decltype(&avformat_write_header) write_header;
  decltype(&av_interleaved_write_frame) interleaved_write_frame;
  decltype(&av_write_trailer) write_trailer;
  decltype(&avformat_free_context) free_context;
  decltype(&av_packet_alloc) packet_alloc;
  decltype(&av_packet_free) packet_free;
  decltype(&av_packet_unref) packet_unref;
  decltype(&av_new_packet) new_packet;
  // video (withVideo)
  decltype(&avcodec_find_decoder) find_decoder = nullptr;
  decltype(&avcodec_find_encoder) find_encoder = nullptr;
  decltype(&avcodec_alloc_context3) alloc_context = nullptr;
  decltype(&avcodec_free_context) free_codec_context = nullptr;
  decltype(&avcodec_parameters_to_context) parameters_to_context = nullptr;
  decltype(&avcodec_parameters_from_context) parameters_from_context = nullptr;
  decltype(&avcodec_open2) open_codec = nullptr;
  decltype(&avcodec_send_packet) send_packet = nullptr;
  decltype(&avcodec_receive_frame) receive_frame = nullptr;
  decltype(&avcodec_send_frame) send_frame = nullptr;
  decltype(&avcodec_receive_packet) receive_packet = nullptr;
  decltype(&avcodec_get_name) codec_name = nullptr;
  decltype(&av_frame_alloc) frame_alloc = nullptr;
  decltype(&av_frame_free) frame_free = nullptr;
  decltype(&av_frame_get_buffer) frame_get_buffer = nullptr;
  decltype(&av_frame_make_writable) frame_make_writable = nullptr;
  decltype(&sws_getCachedContext) sws_cached_context = nullptr;
  decltype(&sws_scale) sws_scale_frame = nullptr;
  decltype(&sws_freeContext) sws_free = nullptr;

 private:
  explicit LibAv(bool video);
  std::string error_;
};

/// Encodes pictures given as luma planes (grey: chroma neutral) into MPEG-2 video packets
/// for a transport stream's video stream, at a fixed quantiser, one thread, no B pictures
/// (so the same pictures always give the same bytes, and each packet is presented when it
/// is decoded).
class VideoEncoder {
 public:
  /// @p nominal_hz: the rate the sequence header states (MPEG-2 knows only a few).
  VideoEncoder(const LibAv& av, int width, int height, double nominal_hz);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;
  /// The stream's codec parameters into @p stream.
  void describe(AVStream* stream) const;
  /// Picture @p index (luma, width × height row by row): its packets to @p write
  /// (presentation index in pts). A null @p luma flushes the encoder.
  template <typename Write>
  void encode(const std::uint8_t* luma, std::int64_t index, Write&& write) {
    send(luma, index);
    while (AVPacket* p = receive()) {
      write(p);
      av_.packet_unref(p);
    }
  }

 private:
  void send(const std::uint8_t* luma, std::int64_t index);
  AVPacket* receive();
  const LibAv& av_;
  AVCodecContext* context_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
};

/// Decodes one video stream into BGR pictures (libswscale from whatever pixel format).
class VideoDecoder {
 public:
  /// Throws InputError when no decoder of the stream's codec is there.
  VideoDecoder(const LibAv& av, const AVStream* stream);
  ~VideoDecoder();
  VideoDecoder(const VideoDecoder&) = delete;
  VideoDecoder& operator=(const VideoDecoder&) = delete;
  /// The pictures @p packet completes (none while the decoder waits for more data), each
  /// stamped with its presentation time in s on the stream's clock; a null @p packet
  /// (the stream's end) gives those the decoder still holds.
  std::vector<VideoFrame> decode(const AVPacket* packet);
  /// Packets the decoder refused and pictures it gave without a time, a size or a pixel
  /// format libswscale converts.
  std::uint64_t refused() const { return refused_; }

 private:
  const LibAv& av_;
  AVRational time_base_;
  AVCodecContext* context_ = nullptr;
  AVFrame* frame_ = nullptr;
  SwsContext* sws_ = nullptr;
  std::uint64_t refused_ = 0;
};

}  // namespace klv
}  // namespace sea_target_geolocation

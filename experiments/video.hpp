// `swarmsim video`: an episode as an MP4. Frames are composed here (top view with obstacles,
// trails and waypoints; one drone's gray frame with its boxes and its depth frame) and piped as
// raw RGB to Debian's ffmpeg, which encodes H.264.
#pragma once

#include <string>
#include <sys/types.h>
#include <vector>

#include "engine/data.hpp"
#include "engine/model.hpp"
#include "experiments/draw.hpp"

namespace swarmsim::experiments {

// The full path of `program` on $PATH, "" when there is none.
std::string find_on_path(const std::string& program);

// An ffmpeg child process reading width x height RGB frames on its stdin. The MP4 is written to
// a temporary name and renamed over `path` by finish(), so a killed run leaves no half video.
class FfmpegWriter {
 public:
  // ConfigError when ffmpeg is not on $PATH; width and height must be even (yuv420p).
  FfmpegWriter(const std::string& path, int width, int height, double fps);
  ~FfmpegWriter();  // unfinished: ends ffmpeg, removes the temporary file
  FfmpegWriter(const FfmpegWriter&) = delete;
  FfmpegWriter& operator=(const FfmpegWriter&) = delete;
  void write(const Canvas& frame);  // WriteError when ffmpeg stopped reading
  void finish();                    // waits for ffmpeg; WriteError when it failed

 private:
  std::string path_, tmp_;
  int width_, height_;
  int pipe_ = -1;   // write end of ffmpeg's stdin
  pid_t pid_ = -1;
};

// Composes the frames of one episode: the top view (size x size px) on the left, the chosen
// agent's gray frame (boxes in green) above its depth frame (turbo colour map) on the right.
class EpisodeFilm {
 public:
  // Framed on the episode's own scene (d after reset).
  EpisodeFilm(const engine::Data& d, int agent, int size, double speed);
  int width() const { return 2 * size_; }
  int height() const { return size_; }
  // The frame of the tick d is at (its observation: state, frames and boxes); adds to the trails.
  Canvas frame(const engine::Model& m, const engine::Data& d);

 private:
  double px_x(double x) const { return (x - x0_) * scale_; }
  double px_y(double y) const { return size_ - (y - y0_) * scale_; }  // north up
  Canvas top_view(const engine::Model& m, const engine::Data& d) const;
  Canvas camera_column(const engine::Model& m, const engine::Data& d) const;

  int agent_, size_;
  double speed_;
  double x0_ = 0, y0_ = 0, scale_ = 1;            // world (m) -> px of the top view
  std::vector<std::vector<engine::Vec3>> trails_;  // (n)(ticks so far) m
};

}  // namespace swarmsim::experiments

#include "experiments/video.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "engine/atomic_file.hpp"
#include "engine/config_io.hpp"
#include "engine/failure.hpp"
#include "engine/world.hpp"

extern char** environ;

namespace swarmsim::experiments {

namespace fs = std::filesystem;

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

FfmpegWriter::FfmpegWriter(const std::string& path, int width, int height, double fps)
    : path_(path), tmp_(engine::temporary_path(path)), width_(width), height_(height) {
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty())
    throw engine::ConfigError("video: ffmpeg is not on PATH (Debian: apt-get install ffmpeg)");
  char rate[32], size[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  const std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo",
                                         "-pix_fmt", "rgb24", "-s", size, "-framerate", rate, "-i", "-",
                                         "-c:v", "libx264", "-preset", "veryfast", "-crf", "23", "-pix_fmt",
                                         "yuv420p", "-movflags", "+faststart", "-f", "mp4", tmp_};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int fds[2];
  if (::pipe(fds) != 0) throw engine::WriteError(path + ": pipe: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    throw engine::WriteError(path + ": cannot start " + ffmpeg + ": " + std::strerror(rc));
  }
  pipe_ = fds[1];
  ::fcntl(pipe_, F_SETFD, FD_CLOEXEC);
  // A dead ffmpeg makes write() fail with EPIPE instead of killing this process.
  std::signal(SIGPIPE, SIG_IGN);
}

FfmpegWriter::~FfmpegWriter() {
  if (pid_ < 0) return;
  if (pipe_ >= 0) ::close(pipe_);
  ::kill(pid_, SIGTERM);
  ::waitpid(pid_, nullptr, 0);
  std::error_code ec;
  fs::remove(tmp_, ec);
}

void FfmpegWriter::write(const Canvas& frame) {
  if (frame.width != width_ || frame.height != height_)
    throw std::logic_error("FfmpegWriter: frame size differs from the stream's");
  const std::uint8_t* p = frame.rgb.data();
  std::size_t left = frame.rgb.size();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw engine::WriteError(path_ + ": ffmpeg stopped reading frames: " + std::strerror(errno));
    p += n, left -= static_cast<std::size_t>(n);
  }
}

void FfmpegWriter::finish() {
  ::close(pipe_);
  pipe_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::error_code ec;
    fs::remove(tmp_, ec);
    throw engine::WriteError(path_ + ": ffmpeg failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
  }
  engine::commit_file(tmp_, path_);
}

namespace {

constexpr Rgb kWhite{250, 250, 250}, kObstacle{120, 120, 120}, kWaypoint{30, 110, 220}, kCrash{220, 30, 30},
    kFailed{150, 150, 150}, kText{20, 20, 20}, kBoxGreen{40, 220, 60};

// A distinct colour per agent.
Rgb agent_colour(int i) {
  std::uint8_t c[3];
  turbo(0.1 + 0.8 * std::fmod(0.618034 * i, 1.0), c);
  return {c[0], c[1], c[2]};
}

// `src` (w x h, 1 or 3 channels) scaled by nearest neighbour to fit dst_w x dst_h keeping its shape.
Canvas fit(const std::vector<std::uint8_t>& src, int w, int h, int channels, int dst_w, int dst_h) {
  const double s = std::min(static_cast<double>(dst_w) / w, static_cast<double>(dst_h) / h);
  Canvas out(std::max(1, static_cast<int>(w * s)), std::max(1, static_cast<int>(h * s)), kWhite);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const std::size_t p = static_cast<std::size_t>(std::min(h - 1, static_cast<int>(y / s))) * w +
                            std::min(w - 1, static_cast<int>(x / s));
      const std::uint8_t* v = &src[channels * p];
      out.put(x, y, channels == 1 ? Rgb{v[0], v[0], v[0]} : Rgb{v[0], v[1], v[2]});
    }
  return out;
}

}  // namespace

EpisodeFilm::EpisodeFilm(const engine::Data& d, int agent, int size, double speed)
    : agent_(agent), size_(size), speed_(speed), trails_(d.n) {
  // The top view holds the episode's own obstacles, starts and waypoints, with a margin.
  const engine::Scene& scene = d.world->scene;
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  const auto grow = [&](double x, double y, double r) {
    lo[0] = std::min(lo[0], x - r), lo[1] = std::min(lo[1], y - r);
    hi[0] = std::max(hi[0], x + r), hi[1] = std::max(hi[1], y + r);
  };
  for (const auto& c : scene.cylinders) grow(c.x, c.y, c.radius);
  for (const auto& b : scene.boxes) grow(b.min[0], b.min[1], 0), grow(b.max[0], b.max[1], 0);
  for (const auto& p : scene.starts) grow(p[0], p[1], 0);
  for (const auto& p : scene.waypoints) grow(p[0], p[1], scene.acceptance_radius);
  const double margin = 3.0, side = std::max(hi[0] - lo[0], hi[1] - lo[1]) + 2 * margin;
  scale_ = size_ / side;
  x0_ = 0.5 * (lo[0] + hi[0]) - 0.5 * side;
  y0_ = 0.5 * (lo[1] + hi[1]) - 0.5 * side;
}

Canvas EpisodeFilm::top_view(const engine::Model& m, const engine::Data& d) const {
  Canvas c(size_, size_, kWhite);
  const engine::Scene& scene = d.world->scene;
  for (const auto& b : scene.boxes)
    c.fill_rect(static_cast<int>(px_x(b.min[0])), static_cast<int>(px_y(b.max[1])), static_cast<int>(px_x(b.max[0])),
                static_cast<int>(px_y(b.min[1])), kObstacle);
  for (const auto& cyl : scene.cylinders) c.fill_disc(px_x(cyl.x), px_y(cyl.y), cyl.radius * scale_, kObstacle);
  for (std::size_t k = 0; k < scene.waypoints.size(); ++k) {
    const auto& w = scene.waypoints[k];
    c.circle(px_x(w[0]), px_y(w[1]), scene.acceptance_radius * scale_, kWaypoint);
    c.text(static_cast<int>(px_x(w[0])) - 2, static_cast<int>(px_y(w[1])) - 3, std::to_string(k + 1), kWaypoint);
  }
  for (int i = 0; i < d.n; ++i)
    for (std::size_t k = 1; k < trails_[i].size(); ++k)
      c.line(px_x(trails_[i][k - 1].x()), px_y(trails_[i][k - 1].y()), px_x(trails_[i][k].x()),
             px_y(trails_[i][k].y()), agent_colour(i));
  const double r = std::max(2.0, m.cfg.quad.r_body * scale_);
  for (int i = 0; i < d.n; ++i) {
    if (engine::gone(d, i)) continue;
    const double x = px_x(d.pos[i].x()), y = px_y(d.pos[i].y());
    const Rgb col = d.crashed[i] ? kCrash : engine::failed(d, i) ? kFailed : agent_colour(i);
    c.fill_disc(x, y, i == agent_ ? 1.6 * r : r, col);
    if (i == agent_)  // the filmed drone: its line of sight
      c.line(x, y, x + 4 * r * std::cos(d.heading[i]), y - 4 * r * std::sin(d.heading[i]), kText);
  }
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "t = %.1f s  x%g", d.t, speed_);
  c.text(6, 6, stamp, kText, std::max(1, size_ / 240));
  return c;
}

Canvas EpisodeFilm::camera_column(const engine::Model& m, const engine::Data& d) const {
  const auto& s = m.cfg.sensors;
  Canvas col(size_, size_, kWhite);
  const std::span<const std::uint8_t> g = engine::gray_of(m, d, agent_);
  Canvas gray = fit(std::vector<std::uint8_t>(g.begin(), g.end()), s.gray.width, s.gray.height, 1, size_, size_ / 2);
  const std::span<const float> boxes = engine::detections_of(m, d, agent_);
  for (std::size_t k = 0; k + engine::kBoxSize <= boxes.size(); k += engine::kBoxSize)
    draw_box(gray.rgb, gray.width, gray.height, {boxes[k], boxes[k + 1], boxes[k + 2], boxes[k + 3]}, kBoxGreen.data());
  col.paste(gray, (size_ - gray.width) / 2, 0);
  const std::span<const float> z = engine::depth_of(m, d, agent_);
  std::vector<std::uint8_t> depth_rgb(3 * z.size());
  for (std::size_t p = 0; p < z.size(); ++p) turbo(1.0 - z[p] / s.max_range, &depth_rgb[3 * p]);
  const Canvas depth = fit(depth_rgb, s.depth.width, s.depth.height, 3, size_, size_ - gray.height - 2);
  col.paste(depth, (size_ - depth.width) / 2, gray.height + 2);
  const int scale = std::max(1, size_ / 240);
  const std::string label = "agent " + std::to_string(agent_);
  col.fill_rect(0, gray.height - 11 * scale, static_cast<int>(label.size()) * 6 * scale + 6, gray.height - 1, kWhite);
  col.text(3, gray.height - 9 * scale, label, kText, scale);
  return col;
}

Canvas EpisodeFilm::frame(const engine::Model& m, const engine::Data& d) {
  for (int i = 0; i < d.n; ++i) trails_[i].push_back(d.pos[i]);
  Canvas out(width(), height(), kWhite);
  out.paste(top_view(m, d), 0, 0);
  out.paste(camera_column(m, d), size_, 0);
  return out;
}

}  // namespace swarmsim::experiments

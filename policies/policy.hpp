// What chooses the actions in the gap between engine::observe and engine::advance.
#pragma once

#include <span>
#include <string>

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::policies {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  // True when the policy reads d.gray / d.depth / d.detections (the model then renders them).
  virtual bool reads_frames() const { return false; }
  // True when it reads the gray pixels (d.gray), not only the detections found in them; only
  // then does the gray camera cast every pixel (sensors.gray_frame: auto).
  virtual bool reads_gray() const { return reads_frames(); }
  // Throws engine::ConfigError when the policy cannot run on `cfg` (callers check before they
  // write anything); begin() checks again.
  virtual void check(const engine::EngineConfig& cfg) const {}
  // Called once before the first tick with every episode of the batch; per-episode state is
  // keyed by Data::slot.
  virtual void begin(const engine::Model& m, std::span<engine::Data* const> episodes) {}
  // Writes d.action (desired velocity, m/s) for every agent of every live episode.
  virtual void act(const engine::Model& m, std::span<engine::Data* const> live) = 0;
};

}  // namespace swarmsim::policies

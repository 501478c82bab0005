// The trained student as a Policy: every agent of every live episode in one batch, one tick
// at a time, with per-agent TCN histories keyed by Data::slot (reset by begin()).
#pragma once

#include <string>
#include <vector>

#include "policies/encoder.hpp"
#include "policies/nn/network.hpp"
#include "policies/policy.hpp"
#include "policies/weights.hpp"

namespace swarmsim::policies {

class StudentPolicy : public Policy {
 public:
  // Throws engine::ConfigError naming the file when it cannot be used. begin() refuses an
  // experiment whose cameras differ from the ones recorded in the weights.
  explicit StudentPolicy(const std::string& weights_path);
  explicit StudentPolicy(Weights w, std::string source = "in-memory weights");

  std::string name() const override { return "student"; }
  bool reads_frames() const override { return true; }
  bool reads_gray() const override { return false; }  // the detections, through ObservationEncoder
  // The cameras it was trained on, and depth frames at least as large as its input.
  void check(const engine::EngineConfig& cfg) const override;
  void begin(const engine::Model& m, std::span<engine::Data* const> episodes) override;
  // Actions are the network's (tanh * output_scale of the weight file); engine::limit_command applies
  // the experiment's v_max / a_max afterwards.
  void act(const engine::Model& m, std::span<engine::Data* const> live) override;

  const nn::Network& network() const { return net_; }

 private:
  Weights w_;
  std::string source_;  // where the weights came from, for error messages
  nn::Network net_;
  ObservationEncoder encoder_;  // an agent's observations -> its input tick
  BoxFeatures features_;  // how the detection branch reads boxes on the experiment's gray camera
  std::vector<std::vector<float>> history_;  // [slot] (n * history_size) past TCN inputs
  std::vector<int> ticks_;                   // [slot] ticks acted so far
  nn::Inputs<float> in_;
  nn::Tape<float> tape_;
  std::vector<float*> rings_;
  std::vector<int> col_ticks_;
};

}  // namespace swarmsim::policies

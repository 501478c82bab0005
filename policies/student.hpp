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
  BoxFeatures features_;  // how the detection branch reads boxes on the experiment's gray camera
  std::vector<std::vector<float>> history_;  // [slot] (n * history_size) past TCN inputs
  std::vector<int> ticks_;                   // [slot] ticks acted so far
  // One per thread: a contiguous share of the batch's columns. An agent's command depends on its
  // own column alone (Product::kPerColumn), so how the batch is shared changes no bit.
  struct Share {
    explicit Share(const StudentConfig& cfg) : encoder(cfg) {}
    ObservationEncoder encoder;  // an agent's observations -> its input tick
    nn::Inputs<float> in;
    nn::Tape<float> tape;
    std::vector<float*> rings;   // (columns) each column's TCN history
    std::vector<int> ticks;      // (columns) ticks each column's agent has acted
  };
  std::vector<Share> shares_;
  std::vector<std::pair<engine::Data*, int>> columns_;  // (episode, agent) of each batch column
};

}  // namespace swarmsim::policies

// Wind (wind: in the experiment): the mean plus Dryden gusts, one field for the swarm, acting on
// every drone through the drag of engine/dynamics (QuadInput::wind).
#pragma once

#include "engine/data.hpp"
#include "engine/model.hpp"

namespace swarmsim::engine {

// Draws the first gust from the process's stationary distribution (nothing when wind is off).
void reset_wind(const Model& m, Data& d);
// Episode stage at the start of a tick: d.wind for each inner tick of the coming advance.
void step_wind(const Model& m, Data& d);

}  // namespace swarmsim::engine

// Loads a scenario, flies it and prints how it ended and the touchdown speed: the smallest
// program that embeds the simulator (examples/cpp/CMakeLists.txt builds it against prps::prps).
#include <cstdio>
#include <exception>

#include "prps/io/scenario.hpp"
#include "prps/sim/simulation.hpp"
#include "prps/system/prps_model.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.toml\n", argv[0]);
    return 2;
  }
  try {
    const prps::io::Scenario sc = prps::io::load_scenario(argv[1]);
    const prps::system::PrpsModel model(sc.params);
    const prps::sim::RunResult r = prps::sim::simulate(model, sc.q0, sc.u0, sc.integrator, sc.run);
    std::printf("%s: %s at t = %.3f s\n", sc.name.c_str(), prps::sim::to_string(r.status),
                r.t_final_s);
    if (r.status == prps::sim::RunStatus::kGround) {
      std::printf("touchdown vertical speed %.3f m/s, at sea-level density %.3f m/s\n",
                  -r.metrics.final_velocity_N.x(), r.metrics.final_rate_of_descent_sl_m_per_s);
    }
    return r.status == prps::sim::RunStatus::kGround || r.status == prps::sim::RunStatus::kCompleted
               ? 0
               : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

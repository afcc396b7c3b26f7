#include "prps/sim/time_history.hpp"

#include <stdexcept>

namespace prps::sim {

std::size_t TimeHistory::index(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].name == name) return i;
  }
  throw std::out_of_range("time history has no column '" + name + "'");
}

}  // namespace prps::sim

// Short holds at side nodes on metered maps (mrpp/planners/corridor_metered_holds.hpp).

#include "mrpp/planners/corridor_metered_holds.hpp"

namespace mrpp::planners {

double metered_hold_max_s(bool metered, double configured, double metered_s) {
  return metered && metered_s > 0 ? metered_s : configured;
}

}  // namespace mrpp::planners

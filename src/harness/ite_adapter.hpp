#pragma once
// `tres adapt --algorithm ite`: Intelligent Trial and Error (src/ite) on the run's robot, from
// a behaviour map file made beforehand by `tres ite-map` (harness/ite_map_file.hpp).
#include "harness/adapt_algorithms.hpp"

namespace tres::harness {

Algorithm ite_algorithm();  // its entry of algorithms()

}  // namespace tres::harness

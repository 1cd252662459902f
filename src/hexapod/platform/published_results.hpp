#pragma once
// The hexapod's published results: Koos, Cully & Mouret 2013, on the real robot.
#include <memory>

#include "platform/published_results.hpp"

namespace tres::hexapod {

std::shared_ptr<const platform::PublishedResults> koos_2013();

}  // namespace tres::hexapod

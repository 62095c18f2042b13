#pragma once
// `haptoscope features edges` and `haptoscope features rank` (recognition by parts, thesis §8.2,
// §9.1): dispatched from command_features.cpp.

#include <string>
#include <vector>

namespace haptoscope::app {

int features_edges(const std::vector<std::string>& args);  // Tactile-Image edge figures of a session
int features_rank(const std::vector<std::string>& args);   // §9.1.3 mean rank of the true database point

}  // namespace haptoscope::app

#pragma once
// The results-cache key of the run a render recipe shows, derived the way the engine derives it: a
// recipe records the parameters it asked for (sigma_eef = -1, "from the session", by default); the
// engine runs and stores effective_params(params, method, session metadata) under their params_hash
// (core/engine/session_params.hpp, engine.hpp RunSummary::params_hash).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/engine/session_params.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::viewer_test {

// "" (with a test failure) when the recipe or the session cannot be read.
inline std::string stored_params_hash(const std::filesystem::path& session_path,
                                      const nlohmann::json& recipe) {
  recognition::Method method{};
  if (!recognition::parse_method(recipe.at("method").get<std::string>(), method)) {
    ADD_FAILURE() << "recipe method " << recipe.at("method");
    return "";
  }
  auto params = recognition::params_from_json(recipe.at("params").dump(), "recipe params");
  auto session = session::read_session(session_path.string());
  if (!params || !session) {
    ADD_FAILURE() << (params ? session.error().message : params.error().message);
    return "";
  }
  return recognition::params_hash(engine::effective_params(*params, method, session->metadata));
}

}  // namespace haptoscope::viewer_test

// make_recognizer (recognizer.hpp): the four methods of METHOD.md §4-§7.

#include "core/recognition/recognizer.hpp"

#include "core/recognition/hypothesis_state.hpp"

namespace haptoscope::recognition {

std::unique_ptr<Recognizer> make_recognizer(Method method, const database::Database& db,
                                            const RecognitionParams& params, std::uint64_t seed) {
  return make_recognizer(method, db, params, seed, field_ops());
}

std::unique_ptr<Recognizer> make_recognizer(Method method, const database::Database& db,
                                            const RecognitionParams& params, std::uint64_t seed,
                                            const HypothesisOps& ops) {
  switch (method) {
    case Method::batch_ransac:
      return detail::make_batch_ransac(db, params, seed, false, ops);
    case Method::batch_ransac_icp:
      return detail::make_batch_ransac(db, params, seed, true, ops);
    case Method::bricpsf:
      return detail::make_bricpsf_static(db, params, seed, ops);
    case Method::bricpsf_movable:
      return detail::make_bricpsf_movable(db, params, seed, ops);
    case Method::parts:  // needs the part database (core/parts): the engine gets it from a factory
      return nullptr;
  }
  return nullptr;
}

}  // namespace haptoscope::recognition

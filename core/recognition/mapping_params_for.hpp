#pragma once
// RecognitionParams -> the mapper's parameters: the fusion, free-space and §9.1 names they share.
// Header-only (both are plain structs), so that every user of the mapper (engine, benches, parts,
// annotation) takes the same values without linking the engine.

#include "core/mapping/mapping_params.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {

[[nodiscard]] inline mapping::MappingParams mapping_params_for(const RecognitionParams& params) {
  mapping::MappingParams m;
  m.voxel_leaf = params.voxel_leaf;
  m.s_objmax = params.s_objmax;
  m.res_free = params.res_free;
  m.contact_threshold = params.contact_threshold;
  m.sigma_sensel = params.sigma_sensel;
  m.tactile_image_features = params.tactile_image_features;  // §9.1 (Eq 9.1)
  m.feature_radius = params.feature_radius;
  return m;
}

}  // namespace haptoscope::recognition

# Dependency direction inside core (DESIGN.md): engine -> recognition -> features/mapping -> geometry.
add_subdirectory(common)
add_subdirectory(assets)
add_subdirectory(geometry)
add_subdirectory(storage)
add_subdirectory(features)
add_subdirectory(recognition)
add_subdirectory(session)
add_subdirectory(annotation)
add_subdirectory(sensor)
add_subdirectory(mapping)
add_subdirectory(sim)
add_subdirectory(exploration)
add_subdirectory(recording)
add_subdirectory(database)
add_subdirectory(engine)
add_subdirectory(parts)
add_subdirectory(eval)

add_library(haptoscope_core INTERFACE)
target_link_libraries(haptoscope_core INTERFACE
  haptoscope_common haptoscope_assets haptoscope_geometry haptoscope_storage haptoscope_features haptoscope_recognition haptoscope_session haptoscope_annotation haptoscope_sensor haptoscope_mapping haptoscope_sim
  haptoscope_exploration haptoscope_recording haptoscope_database haptoscope_engine haptoscope_eval haptoscope_parts)

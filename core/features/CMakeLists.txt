# PCL is private to this module and confined to pcl_features.cpp (DESIGN.md). Debian's pcl_* imported
# targets carry VTK/Qt in their INTERFACE_LINK_LIBRARIES although the libraries do not need them, so
# link the library files themselves and add PCL's own include directory as SYSTEM (-Werror must not
# fire on PCL headers; Eigen, Boost and FLANN come from system directories already).
haptoscope_module(features DEPS haptoscope_sensor haptoscope_geometry)
set(pcl_dirs ${PCL_INCLUDE_DIRS})
list(FILTER pcl_dirs INCLUDE REGEX "pcl")
target_include_directories(haptoscope_features SYSTEM PRIVATE ${pcl_dirs})
target_link_libraries(haptoscope_features PRIVATE
  ${PCL_FEATURES_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY} ${PCL_COMMON_LIBRARY})
# OpenCV draws the feature-study heat maps (heatmap_figure.cpp only); its imported targets' include
# directories are SYSTEM already.
target_link_libraries(haptoscope_features PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)

haptoscope_module(sensor DEPS haptoscope_geometry)
# OpenCV (Canny + Sobel on Tactile Images) stays inside tactile_edges.cpp; its imported targets'
# include directories are SYSTEM already.
target_link_libraries(haptoscope_sensor PRIVATE opencv_core opencv_imgproc)

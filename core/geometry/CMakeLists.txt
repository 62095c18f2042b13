haptoscope_module(geometry DEPS haptoscope_common Eigen3::Eigen PRIVATE_DEPS nanoflann::nanoflann Threads::Threads)

rcbench_library(rcbench_core DEPS Eigen3::Eigen PkgConfig::FFTW3 Threads::Threads)

rcbench_library(rcbench_plant DEPS rcbench_core rcbench_io Ceres::ceres)

add_library(tres_regression STATIC gaussian_process.cpp gp_classifier.cpp linear_nu_svr.cpp matern.cpp)
target_include_directories(tres_regression PUBLIC ${TRES_INCLUDE_DIRS} ${LIBSVM_INCLUDE_DIR})
target_link_libraries(tres_regression PUBLIC tres_core TBB::tbb Eigen3::Eigen fmt::fmt ${LIBSVM_LIBRARY})

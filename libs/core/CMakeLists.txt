configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/lm/version.h @ONLY)
add_library(lm_core image.cpp texels.cpp atomic_write.cpp hash.cpp)
add_library(lm::core ALIAS lm_core)
target_include_directories(lm_core PUBLIC ${CMAKE_SOURCE_DIR}/libs ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(lm_core PRIVATE TBB::tbb lm_warnings)

lm_add_test(test_core SOURCES image_test.cpp texels_test.cpp bilinear_test.cpp atomic_write_test.cpp random_test.cpp LIBS lm::core TBB::tbb)

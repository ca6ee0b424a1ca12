add_library(lm_compose expression.cpp layers.cpp dilate.cpp smooth.cpp seams.cpp preview.cpp engine_lightmap.cpp
  engine_scene.cpp written_files.cpp)
add_library(lm::compose ALIAS lm_compose)
target_link_libraries(lm_compose PUBLIC lm::core lm::scene lm::warp Eigen3::Eigen PRIVATE lm::exr TBB::tbb lm_warnings)

lm_add_test(test_compose
  SOURCES expression_test.cpp layers_test.cpp dilate_test.cpp smooth_test.cpp seams_test.cpp preview_test.cpp engine_lightmap_test.cpp
  LIBS lm::compose lm::exr TBB::tbb)

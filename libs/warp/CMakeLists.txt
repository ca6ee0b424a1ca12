add_library(lm_warp warp_grid.cpp lightmap_pages.cpp warp_inverse.cpp warped_padding.cpp image_cover.cpp damping.cpp)
add_library(lm::warp ALIAS lm_warp)
target_link_libraries(lm_warp PUBLIC lm::core lm::check Eigen3::Eigen PRIVATE lm::exr CGAL::CGAL TBB::tbb lm_warnings)

lm_add_test(test_warp SOURCES warp_grid_test.cpp warp_inverse_test.cpp warped_padding_test.cpp image_cover_test.cpp damping_test.cpp LIBS lm::warp lm::exr)

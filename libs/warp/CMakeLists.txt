add_library(lm_warp warp_grid.cpp refine.cpp damping.cpp remap.cpp)
add_library(lm::warp ALIAS lm_warp)
target_link_libraries(lm_warp PUBLIC lm::core lm::scene lm::check
                      PRIVATE lm::exr CGAL::CGAL TBB::tbb nlohmann_json::nlohmann_json lm_warnings)

lm_add_test(test_warp SOURCES warp_grid_test.cpp refine_test.cpp damping_test.cpp remap_test.cpp shared_meshes_test.cpp
            LIBS lm::warp lm::atlas lm::exr TBB::tbb)

add_library(lm_cli page_files.cpp run_tool.cpp)
add_library(lm::cli ALIAS lm_cli)
target_link_libraries(lm_cli PUBLIC lm::core CLI11::CLI11 PRIVATE TBB::tbb lm_warnings)

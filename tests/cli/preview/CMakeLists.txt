lm_add_test(test_preview_cli SOURCES preview_cli_test.cpp preview_pages_test.cpp
            LIBS lm::scene lm::exr nlohmann_json::nlohmann_json)
target_include_directories(test_preview_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/cli)
add_dependencies(test_preview_cli preview unwrap bake)  # unwrap and bake: the multi-page room

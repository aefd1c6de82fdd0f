# The configuration: the parameter table, TOML parsing and validation (no engine dependency).
add_library(gs_config STATIC config.cpp)
target_include_directories(gs_config PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(gs_config PUBLIC tomlplusplus::tomlplusplus cereal::cereal)

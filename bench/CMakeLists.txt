# The benchmark prints figures; it is not part of the test suite.
add_executable(kneesim_bench kneesim_bench.cc)
set_target_properties(kneesim_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
target_link_libraries(kneesim_bench PRIVATE kneesim::kneesim kneesim_warnings)
target_include_directories(kneesim_bench PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # the test meshes
target_compile_definitions(kneesim_bench PRIVATE KNEESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KNEESIM_SHARED_DIR="${KNEESIM_SHARED_DIR}")

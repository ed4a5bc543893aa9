# The kneesim command line. Uses only the public API in include/kneesim.

# The Slurm job-array scripts of `kneesim sweep --slurm-array`: a library of its own so
# that tests/apps/slurm_script_test.cc tests the generation and the quoting directly.
add_library(kneesim_cli_slurm STATIC slurm_script.cc)
target_include_directories(kneesim_cli_slurm PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(kneesim_cli_slurm PRIVATE kneesim::kneesim kneesim_warnings)

add_executable(kneesim_cli
  main.cc
  resources.cc
  run_command.cc
  run_options.cc
  option_checks.cc
  sensitivity_command.cc
  sweep_command.cc
  study_command.cc
  parameters_command.cc
  mesh_info_command.cc
  loads_check_command.cc
  loads_generate_command.cc
  implant_command.cc
  implant_info_command.cc
  patella_info_command.cc
  native_patella_report.cc
  convert_command.cc
  plot_command.cc
  export_command.cc
  fe_check_command.cc
  knee_pose_sample.cc
)
set_target_properties(kneesim_cli PROPERTIES OUTPUT_NAME kneesim
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
target_link_libraries(kneesim_cli PRIVATE kneesim::kneesim kneesim_cli_slurm kneesim_warnings CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_definitions(kneesim_cli PRIVATE KNEESIM_VERSION="${PROJECT_VERSION}"
  KNEESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" KNEESIM_DEFAULT_SHARED_DIR="${KNEESIM_SHARED_DIR}")

# One Catch2 executable; every TEST_CASE is registered with CTest on its own.
include(Catch)
add_executable(kneesim_tests
  test_main.cc
  common/error_test.cc
  math/rotation_test.cc
  math/angle_sequence_test.cc
  math/cardan_angles_test.cc
  math/euler_angles_test.cc
  math/projected_angles_test.cc
  math/helical_axis_test.cc
  math/rotation_conventions_test.cc
  math/patellofemoral_kinematics_test.cc
  math/convert_cli_test.cc
  geometry/triangle_mesh_test.cc
  implant/implant_description_io_test.cc
  implant/parametric_implant_test.cc
  numerics/implicit_integrator_test.cc
  mechanics/mesh_contact_test.cc
  mechanics/rigid_body_test.cc
  model/knee_equilibrium_test.cc
  geometry/mesh_io_test.cc
  geometry/mesh_validation_test.cc
  implant/opensim_implant_import_test.cc
  apps/mesh_info_command_test.cc
  loads/load_series_reader_test.cc
  loads/load_series_writer_test.cc
  loads/activity_reconstruction_test.cc
  apps/loads_commands_test.cc
  apps/bad_input_catalogue_test.cc
  apps/slurm_script_test.cc
  config/configuration_test.cc
  workflow/knee_validation_test.cc
  workflow/simulation_run_test.cc
  workflow/parameter_sweep_test.cc
)
target_link_libraries(kneesim_tests PRIVATE kneesim::kneesim kneesim_cli_slurm kneesim_warnings Catch2::Catch2)
target_compile_definitions(kneesim_tests PRIVATE
  KNEESIM_SHARED_DIR="${KNEESIM_SHARED_DIR}"
  KNEESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KNEESIM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  KNEESIM_CLI_PATH="$<TARGET_FILE:kneesim_cli>")
add_dependencies(kneesim_tests kneesim_cli)
catch_discover_tests(kneesim_tests)

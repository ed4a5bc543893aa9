# One Catch2 executable; every TEST_CASE is registered with CTest on its own.
include(Catch)
add_executable(kneesim_tests
  test_main.cc
  common/error_test.cc
  common/hash_test.cc
  common/input_file_test.cc
  common/toml_nesting_test.cc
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
  geometry/mesh_proximity_test.cc
  geometry/smooth_gap_bound_test.cc
  geometry/lowest_vertex_scan_test.cc
  implant/implant_description_io_test.cc
  implant/parametric_implant_test.cc
  implant/native_patella_test.cc
  implant/polyethylene_thickness_test.cc
  implant/native_patella_mesh_test.cc
  implant/component_placement_test.cc
  geometry/plane_cut_test.cc
  numerics/implicit_integrator_test.cc
  mechanics/contact_law_test.cc
  mechanics/friction_law_test.cc
  mechanics/pair_wrench_test.cc
  mechanics/tension_spring_test.cc
  numerics/newton_solver_test.cc
  geometry/distance_bound_grid_test.cc
  mechanics/mesh_contact_test.cc
  mechanics/point_force_sum_test.cc
  mechanics/rigid_body_test.cc
  mechanics/cable_wrap_test.cc
  model/knee_equilibrium_test.cc
  model/load_split_test.cc
  model/knee_state_snapshot_test.cc
  model/knee_dynamics_test.cc
  solvers/cycle_solver_test.cc
  solvers/quasi_static_cycle_test.cc
  solvers/augmented_lagrangian_cycle_test.cc
  geometry/mesh_io_test.cc
  geometry/mesh_validation_test.cc
  geometry/mesh_shell_checks_test.cc
  implant/opensim_implant_import_test.cc
  apps/mesh_info_command_test.cc
  apps/patella_info_command_test.cc
  loads/load_series_reader_test.cc
  loads/load_series_writer_test.cc
  loads/activity_reconstruction_test.cc
  loads/rig_squat_test.cc
  apps/loads_commands_test.cc
  apps/export_calculix_command_test.cc
  apps/bad_input_catalogue_test.cc
  apps/slurm_script_test.cc
  apps/study_command_test.cc
  config/configuration_test.cc
  config/parameter_registry_test.cc
  workflow/knee_validation_test.cc
  workflow/resurfacing_study_validation_test.cc
  workflow/simulation_run_test.cc
  workflow/run_inputs_test.cc
  workflow/plausibility_check_test.cc
  workflow/placement_before_solve_test.cc
  workflow/output_folder_test.cc
  workflow/parameter_sweep_test.cc
  workflow/study_file_test.cc
  workflow/run_checkpoint_test.cc
  workflow/moment_regression_test.cc
  apps/run_resume_test.cc
  output/results_csv_reader_test.cc
  output/vtk_polydata_test.cc
  output/opensim_export_test.cc
  output/published_comparison_test.cc
  fe/calculix_deck_test.cc
  fe/wedge_layer_mesh_test.cc
  output/study_statistics_test.cc
  fe/knee_pose_check_test.cc
  fe/patellofemoral_deck_test.cc
)
target_link_libraries(kneesim_tests PRIVATE kneesim::kneesim kneesim_cli_slurm kneesim_warnings Catch2::Catch2)
target_compile_definitions(kneesim_tests PRIVATE
  KNEESIM_SHARED_DIR="${KNEESIM_SHARED_DIR}"
  KNEESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KNEESIM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  KNEESIM_CLI_PATH="$<TARGET_FILE:kneesim_cli>")
add_dependencies(kneesim_tests kneesim_cli)
# A test that needs ../shared (the Grand Challenge 6 meshes) and finds it absent prints
# "SKIPPED: ... is absent" (KNEESIM_REQUIRE_GC6_OR_SKIP) and is reported skipped.
catch_discover_tests(kneesim_tests PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: .* is absent")

# Tests in Python, with Debian's interpreter (the one its python3-* packages serve;
# a python3 earlier on the PATH, such as a pyenv shim, may not see them).
find_program(KNEESIM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT KNEESIM_PYTHON3)
  find_program(KNEESIM_PYTHON3 NAMES python3 REQUIRED)
endif()
add_test(NAME "VTK files of a run read back with VTK and reproduce its contact and tissue forces"
  COMMAND ${KNEESIM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/output/vtk_output_test.py
          $<TARGET_FILE:kneesim_cli> ${PROJECT_SOURCE_DIR}/loads/knee_bend.csv
          ${CMAKE_CURRENT_BINARY_DIR}/vtk-output-test)
# `kneesim plot` (apps/plot_command.cc, plot/kneesim_plot.py). They need a Python with
# matplotlib and numpy (tools/debian-packages.txt): python3 on PATH, else Debian's
# /usr/bin/python3 (PATH may find another Python first, e.g. a pyenv one without them).
set(KNEESIM_PLOT_PYTHON "")
foreach(candidate python3 /usr/bin/python3)
  find_program(_kneesim_python NAMES ${candidate} NO_CACHE)
  if(_kneesim_python AND NOT KNEESIM_PLOT_PYTHON)
    execute_process(COMMAND ${_kneesim_python} -c "import matplotlib, numpy"
      RESULT_VARIABLE _kneesim_no_matplotlib OUTPUT_QUIET ERROR_QUIET)
    if(_kneesim_no_matplotlib EQUAL 0)
      set(KNEESIM_PLOT_PYTHON ${_kneesim_python})
    endif()
  endif()
  unset(_kneesim_python)
endforeach()
set(KNEESIM_TEST_PLOT_PYTHON "${KNEESIM_PLOT_PYTHON}")  # "" when there is none
if(NOT KNEESIM_PLOT_PYTHON)
  message(WARNING "No python3 with matplotlib and numpy: the plot tests will fail "
                  "(apt-get install python3-matplotlib python3-numpy)")
  set(KNEESIM_PLOT_PYTHON python3)
endif()
# tests/apps/study_command_test.cc draws a study's figures with it ("" when there is none).
target_compile_definitions(kneesim_tests PRIVATE KNEESIM_TEST_PLOT_PYTHON="${KNEESIM_TEST_PLOT_PYTHON}")
set(KNEESIM_PLOT_RUN_DIR "${PROJECT_BINARY_DIR}/test-plot-run")
# A real short simulation, once, for the plot tests. --force: the folder is this
# fixture's own and outlives builds, whose run keys differ (another kneesim version,
# changed defaults); it is replaced, not refused as another run's.
add_test(NAME plot.fixture.sit_down_run
  COMMAND kneesim_cli run --activity sit-down --quiet --force --out "${KNEESIM_PLOT_RUN_DIR}")
set_tests_properties(plot.fixture.sit_down_run PROPERTIES FIXTURES_SETUP plot_run TIMEOUT 900)
# `kneesim plot` on it: figures and report.md, checked by the Python test below.
add_test(NAME plot.cli.run_folder COMMAND kneesim_cli plot "${KNEESIM_PLOT_RUN_DIR}")
set_tests_properties(plot.cli.run_folder PROPERTIES FIXTURES_REQUIRED plot_run FIXTURES_SETUP plot_figures
  ENVIRONMENT "KNEESIM_PYTHON=${KNEESIM_PLOT_PYTHON}"
  PASS_REGULAR_EXPRESSION "report: .*test-plot-run/report.md" TIMEOUT 300)
add_test(NAME plot.python COMMAND ${KNEESIM_PLOT_PYTHON} "${PROJECT_SOURCE_DIR}/plot/test_kneesim_plot.py" -v)
set_tests_properties(plot.python PROPERTIES FIXTURES_REQUIRED "plot_run;plot_figures"
  ENVIRONMENT "KNEESIM_PLOT_RUN_DIR=${KNEESIM_PLOT_RUN_DIR};KNEESIM_CLI=$<TARGET_FILE:kneesim_cli>"
  FAIL_REGULAR_EXPRESSION "skipped" TIMEOUT 900)

# `kneesim sensitivity` (apps/sensitivity_command.cc, plot/kneesim_sensitivity.py)
# needs SALib, which tools/setup.sh installs into the source tree's .venv.
set(KNEESIM_SALIB_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python3")
if(NOT EXISTS "${KNEESIM_SALIB_PYTHON}")
  message(WARNING "No ${KNEESIM_SALIB_PYTHON}: the sensitivity tests will fail (run bash tools/setup.sh)")
  set(KNEESIM_SALIB_PYTHON ${KNEESIM_PLOT_PYTHON})
endif()
add_test(NAME plot.sensitivity COMMAND ${KNEESIM_SALIB_PYTHON} "${PROJECT_SOURCE_DIR}/plot/test_kneesim_sensitivity.py" -v)
set_tests_properties(plot.sensitivity PROPERTIES
  ENVIRONMENT "KNEESIM_CLI=$<TARGET_FILE:kneesim_cli>;KNEESIM_TEST_LOADS=${PROJECT_SOURCE_DIR}/loads/knee_bend.csv"
  FAIL_REGULAR_EXPRESSION "skipped" TIMEOUT 900)

# The finite-element reference's tests that run CalculiX (docs/fe-reference.md): an
# executable of their own whose main exits 77 when ccx is not on PATH, which CTest
# then reports as skipped. Label `fe`; each takes minutes on one core (ctest -L fe,
# or -LE fe to leave them out).
add_executable(kneesim_fe_tests fe/fe_test_main.cc fe/hertz_fe_test.cc fe/calculix_plastic_test.cc
  fe/wedge_layer_ccx_test.cc fe/knee_pose_fe_test.cc fe/knee_flexed_fe_test.cc fe/patellofemoral_fe_test.cc)
target_link_libraries(kneesim_fe_tests PRIVATE kneesim::kneesim kneesim_warnings Catch2::Catch2)
target_compile_definitions(kneesim_fe_tests PRIVATE KNEESIM_SHARED_DIR="${KNEESIM_SHARED_DIR}"
  KNEESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME fe.hertz.rigid_sphere_on_block COMMAND kneesim_fe_tests "[hertz]")
set_tests_properties(fe.hertz.rigid_sphere_on_block PROPERTIES LABELS fe SKIP_RETURN_CODE 77 TIMEOUT 900
  ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME fe.plastic.two_cubes_uniaxial COMMAND kneesim_fe_tests "[plastic]")
set_tests_properties(fe.plastic.two_cubes_uniaxial PROPERTIES LABELS fe SKIP_RETURN_CODE 77 TIMEOUT 120
  ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME fe.knee.first_pose COMMAND kneesim_fe_tests "[knee]")
set_tests_properties(fe.knee.first_pose PROPERTIES LABELS fe SKIP_RETURN_CODE 77 TIMEOUT 600
  ENVIRONMENT "OMP_NUM_THREADS=1")
foreach(angle 15 60 95)
  add_test(NAME fe.knee.flexed_${angle}deg COMMAND kneesim_fe_tests "[flexed${angle}]")
  set_tests_properties(fe.knee.flexed_${angle}deg PROPERTIES LABELS fe SKIP_RETURN_CODE 77 TIMEOUT 600
    ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
add_test(NAME fe.knee.flexed_95deg_elastoplastic COMMAND kneesim_fe_tests "[flexed95ep]")
set_tests_properties(fe.knee.flexed_95deg_elastoplastic PROPERTIES LABELS fe SKIP_RETURN_CODE 77 TIMEOUT 900
  ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME fe.patellofemoral.deep_95deg COMMAND kneesim_fe_tests "[pf95]")
set_tests_properties(fe.patellofemoral.deep_95deg PROPERTIES LABELS fe SKIP_RETURN_CODE 77 TIMEOUT 600
  ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME fe.wedge.plate_uniaxial COMMAND kneesim_fe_tests "[wedge]")
set_tests_properties(fe.wedge.plate_uniaxial PROPERTIES LABELS fe SKIP_RETURN_CODE 77 TIMEOUT 120
  ENVIRONMENT "OMP_NUM_THREADS=1")

# The layer rule, enforced by the build (src/CMakeLists.txt, kneesim_layer): a source of
# the geometry layer sees no header of the layers above it, and those below it.
add_test(NAME "layers: an upward include fails to build, for want of the header"
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${PROJECT_BINARY_DIR}/layer-include/geometry
          ${CMAKE_CURRENT_SOURCE_DIR}/layers/upward_include.cc)
set_tests_properties("layers: an upward include fails to build, for want of the header"
  PROPERTIES PASS_REGULAR_EXPRESSION "kneesim/model/knee_model.h: No such file")
add_test(NAME "layers: a downward include builds"
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${PROJECT_BINARY_DIR}/layer-include/geometry
          ${CMAKE_CURRENT_SOURCE_DIR}/layers/downward_include.cc)

# The Python module's tests (python/tests/, pytest; label python), one CTest case per
# file, with the module from the build tree (BUILD/python). The examples (examples/)
# run in test_examples.py; test_opensim.py reports SKIPPED where `opensim` does not
# import (.ci/run installs it into BUILD/opensim-venv, docs/python.md).
if(KNEESIM_PYTHON)
  set(kneesim_pytest_files test_run.py test_results.py test_errors.py test_convert.py test_sweep.py
      test_examples.py test_install.py test_opensim.py)
  # Tests that run the module in a Python with `opensim` use this interpreter when it
  # exists (a venv over the system site packages), else the module's own.
  set(KNEESIM_OPENSIM_PYTHON "${PROJECT_BINARY_DIR}/opensim-venv/bin/python3" CACHE FILEPATH
      "Python with the opensim package for python/tests/test_opensim.py (skipped when absent)")
  foreach(file IN LISTS kneesim_pytest_files)
    get_filename_component(name "${file}" NAME_WE)
    string(REPLACE "test_" "" name "${name}")
    set(interpreter "${Python_EXECUTABLE}")
    if(file STREQUAL "test_opensim.py")
      set(interpreter sh "${PROJECT_SOURCE_DIR}/python/tests/with_python.sh" "${KNEESIM_OPENSIM_PYTHON}"
                      "${Python_EXECUTABLE}")
    endif()
    add_test(NAME python.${name}
      COMMAND ${interpreter} -m pytest -p no:cacheprovider -q -rs "${PROJECT_SOURCE_DIR}/python/tests/${file}")
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 600
      SKIP_REGULAR_EXPRESSION "[0-9]+ skipped"
      ENVIRONMENT "PYTHONPATH=${KNEESIM_PYTHON_BUILD_DIR};KNEESIM_CLI=$<TARGET_FILE:kneesim_cli>;KNEESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};KNEESIM_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/python-tests;MPLBACKEND=Agg;KNEESIM_BUILD_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}")
  endforeach()
endif()

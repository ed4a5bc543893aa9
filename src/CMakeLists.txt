# The kneesim library: one static library per layer, lowest first. A layer links only
# the layers it may use and compiles against an include tree that holds only their
# headers (kneesim_layer, below), so an upward #include fails to build. The target
# kneesim (what apps, tests and other projects link) is all of them.

# kneesim_layer(NAME SOURCES... [DEPENDS LAYER...] [EXTERNAL TARGET...]): the library
# kneesim_NAME. Its include tree, BUILD/layer-include/NAME/kneesim/, links the header
# folders of NAME and of every layer it depends on, directly or through another.
function(kneesim_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;DEPENDS;EXTERNAL")
  set(closure ${name})
  set(layer_targets)
  foreach(dep IN LISTS arg_DEPENDS)
    get_property(dep_closure GLOBAL PROPERTY KNEESIM_LAYER_CLOSURE_${dep})
    list(APPEND closure ${dep_closure})
    list(APPEND layer_targets kneesim_${dep})
  endforeach()
  list(REMOVE_DUPLICATES closure)
  set_property(GLOBAL PROPERTY KNEESIM_LAYER_CLOSURE_${name} ${closure})
  set(tree "${PROJECT_BINARY_DIR}/layer-include/${name}")
  file(REMOVE_RECURSE "${tree}")
  file(MAKE_DIRECTORY "${tree}/kneesim")
  foreach(layer IN LISTS closure)
    file(CREATE_LINK "${PROJECT_SOURCE_DIR}/include/kneesim/${layer}" "${tree}/kneesim/${layer}" SYMBOLIC)
  endforeach()
  add_library(kneesim_${name} STATIC ${arg_SOURCES})
  target_include_directories(kneesim_${name} PRIVATE "${tree}")
  target_compile_features(kneesim_${name} PUBLIC cxx_std_17)
  target_link_libraries(kneesim_${name} PUBLIC Eigen3::Eigen ${layer_targets} ${arg_EXTERNAL}
                        PRIVATE kneesim_warnings)
  target_compile_definitions(kneesim_${name} PRIVATE KNEESIM_VERSION="${PROJECT_VERSION}")
  set_property(GLOBAL APPEND PROPERTY KNEESIM_LAYERS kneesim_${name})
endfunction()

# common: errors, units, hashes, input files
kneesim_layer(common
  SOURCES
    common/atomic_file.cc
    common/error.cc
    common/hash.cc
    common/input_file.cc
    common/toml_nesting.cc)

# math: rotations, frames, kinematic conventions
kneesim_layer(math
  SOURCES
    math/rotation.cc
    math/angle_sequence.cc
    math/cardan_angles.cc
    math/euler_angles.cc
    math/projected_angles.cc
    math/helical_axis.cc
    math/rotation_conventions.cc
    math/patellofemoral_kinematics.cc
  DEPENDS common)

# numerics: SUNDIALS wrappers
kneesim_layer(numerics
  SOURCES
    numerics/newton_solver.cc
    numerics/pseudo_transient_solver.cc
    numerics/implicit_integrator.cc
  DEPENDS common
  EXTERNAL SUNDIALS::kinsol_shared SUNDIALS::ida_shared SUNDIALS::sunlinsoldense_shared
           SUNDIALS::sunmatrixdense_shared SUNDIALS::nvecserial_shared)

# geometry: meshes, mesh I/O, validation, proximity
kneesim_layer(geometry
  SOURCES
    geometry/triangle_mesh.cc
    geometry/mesh_io.cc
    geometry/mesh_proximity.cc
    geometry/distance_bound_grid.cc
    geometry/smooth_gap_bound.cc
    geometry/lowest_vertex_scan.cc
    geometry/mesh_validation.cc
    geometry/mesh_self_intersection.cc
    geometry/plane_cut.cc
  DEPENDS common math
  EXTERNAL assimp::assimp CGAL::CGAL)

# loads: load series, readers, reconstructed cycles
kneesim_layer(loads
  SOURCES
    loads/load_series_reader.cc
    loads/load_series_writer.cc
    loads/activity_reconstruction.cc
    loads/rig_squat.cc
  DEPENDS common math)

# implant: implant descriptions, parametric implant
kneesim_layer(implant
  SOURCES
    implant/implant_description_io.cc
    implant/implant_description_read.cc
    implant/parametric_implant.cc
    implant/opensim_implant_import.cc
    implant/implant_placement_check.cc
    implant/polyethylene_thickness.cc
    implant/component_placement.cc
    implant/native_patella.cc
    implant/native_patella_mesh.cc
    implant/patellar_facet_angle.cc
    implant/patellar_resurfacing.cc
  DEPENDS common geometry math
  EXTERNAL CGAL::CGAL tinyxml2::tinyxml2 tomlplusplus::tomlplusplus)

# mechanics: contact laws, mesh contact, springs, bodies
kneesim_layer(mechanics
  SOURCES
    mechanics/contact_law.cc
    mechanics/friction_law.cc
    mechanics/pair_wrench.cc
    mechanics/point_force_sum.cc
    mechanics/tension_spring.cc
    mechanics/cable_wrap.cc
    mechanics/mesh_contact.cc
    mechanics/rigid_body.cc
  DEPENDS common geometry math)

# model: the knee assembly, the residual-force split
kneesim_layer(model
  SOURCES
    model/knee_model.cc
    model/load_split.cc
    model/knee_equilibrium.cc
    model/knee_state_snapshot.cc
    model/knee_dynamics.cc
  DEPENDS common geometry implant math mechanics numerics)

# config: the configuration file
kneesim_layer(config
  SOURCES
    config/parameter_registry.cc
    config/configuration.cc
  DEPENDS common model
  EXTERNAL tomlplusplus::tomlplusplus)

# solvers: quasi-static and dynamic cycle solvers
kneesim_layer(solvers
  SOURCES
    solvers/cycle_solver.cc
    solvers/quasi_static_cycle.cc
    solvers/dynamic_cycle.cc
  DEPENDS common loads math model numerics)

# output: results tables, summaries, statistics
kneesim_layer(output
  SOURCES
    output/results_table.cc
    output/run_summary.cc
    output/published_comparison.cc
    output/vtk_polydata.cc
    output/knee_vtk_writer.cc
    output/results_csv_reader.cc
    output/opensim_export.cc
    output/study_statistics.cc
  DEPENDS common geometry math model solvers
  EXTERNAL nlohmann_json::nlohmann_json)

# fe: the finite-element reference (CalculiX decks, structured meshes, runs, output)
kneesim_layer(fe
  SOURCES
    fe/hex_mesh.cc
    fe/wedge_layer_mesh.cc
    fe/calculix_deck.cc
    fe/calculix_runner.cc
    fe/calculix_dat_reader.cc
    fe/hertz_check.cc
    fe/contact_block_mesh.cc
    fe/knee_pose_check.cc
    fe/patellofemoral_pose_check.cc
  DEPENDS common geometry implant mechanics model output)

# workflow: whole runs (results folders), sweeps, checkpoints
kneesim_layer(workflow
  SOURCES
    workflow/simulation_run.cc
    workflow/run_inputs.cc
    workflow/plausibility_check.cc
    workflow/output_folder.cc
    workflow/parameter_sweep.cc
    workflow/run_checkpoint.cc
    workflow/study_file.cc
    workflow/study.cc
  DEPENDS common config implant loads model output solvers
  EXTERNAL nlohmann_json::nlohmann_json Threads::Threads tomlplusplus::tomlplusplus)

get_property(kneesim_layer_targets GLOBAL PROPERTY KNEESIM_LAYERS)
add_library(kneesim INTERFACE)
add_library(kneesim::kneesim ALIAS kneesim)
target_include_directories(kneesim INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kneesim INTERFACE ${kneesim_layer_targets})
set(KNEESIM_LAYER_TARGETS ${kneesim_layer_targets} PARENT_SCOPE)

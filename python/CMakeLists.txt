# The Python module: the extension _kneesim and the package python/kneesim/. In the
# build tree both go to BUILD/python/kneesim/ (the .py files as links to the sources),
# so the tests import it with PYTHONPATH=BUILD/python.
pybind11_add_module(_kneesim
  src/module.cc
  src/errors.cc
  src/data_folders.cc
  src/load_series_binding.cc
  src/model_binding.cc
  src/results_binding.cc
  src/sweep_binding.cc
  src/study_binding.cc
  src/convert_binding.cc)
target_link_libraries(_kneesim PRIVATE kneesim::kneesim kneesim_warnings)
target_compile_definitions(_kneesim PRIVATE KNEESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KNEESIM_DEFAULT_SHARED_DIR="${KNEESIM_SHARED_DIR}")
set(KNEESIM_PYTHON_BUILD_DIR "${PROJECT_BINARY_DIR}/python" PARENT_SCOPE)
set_target_properties(_kneesim PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/python/kneesim")

set(kneesim_python_files __init__.py _results.py _sweep.py _convert.py _vtp.py __init__.pyi py.typed)
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/python/kneesim")
foreach(f IN LISTS kneesim_python_files)
  file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/kneesim/${f}" "${PROJECT_BINARY_DIR}/python/kneesim/${f}" SYMBOLIC)
endforeach()

# Installed as the component `python`: the package into KNEESIM_PYTHON_INSTALL_DIR, or
# for a wheel (pip install ., scikit-build-core) into the wheel's root with the shipped
# loads and meshes beside it (kneesim/data), so that it needs no source tree.
if(DEFINED SKBUILD)
  set(kneesim_python_destination kneesim)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/loads" "${PROJECT_SOURCE_DIR}/meshes" "${PROJECT_SOURCE_DIR}/plot"
          DESTINATION kneesim/data COMPONENT python)
else()
  set(kneesim_python_destination "${KNEESIM_PYTHON_INSTALL_DIR}/kneesim")
endif()
install(TARGETS _kneesim LIBRARY DESTINATION "${kneesim_python_destination}" COMPONENT python)
list(TRANSFORM kneesim_python_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/kneesim/")
install(FILES ${kneesim_python_files} DESTINATION "${kneesim_python_destination}" COMPONENT python)

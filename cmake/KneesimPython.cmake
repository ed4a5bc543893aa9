# The Python module (python/): built when pybind11 and a Python with its development
# files are found (Debian: pybind11-dev, python3-pybind11, python3-dev via those),
# unless KNEESIM_PYTHON is OFF. Debian's /usr/bin/python3 is preferred to a python3
# earlier on PATH (a pyenv shim), so that the module fits the system Python the
# README's setup serves; pip's build (scikit-build-core) passes its own interpreter.
if(NOT DEFINED SKBUILD AND NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    # pybind11 from PyPI (pip's build environment) keeps its CMake files in the package.
    execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pybind11; print(pybind11.get_cmake_dir())"
      OUTPUT_VARIABLE _kneesim_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(_kneesim_pybind11_dir)
      find_package(pybind11 2.10 CONFIG QUIET PATHS "${_kneesim_pybind11_dir}" NO_DEFAULT_PATH)
    endif()
  endif()
endif()
set(_kneesim_python_default OFF)
if(Python_FOUND AND pybind11_FOUND)
  set(_kneesim_python_default ON)
endif()
option(KNEESIM_PYTHON "Build the Python module kneesim (needs pybind11 and Python development files)"
       ${_kneesim_python_default})
if(KNEESIM_PYTHON AND NOT (Python_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "KNEESIM_PYTHON is ON but pybind11 or Python's development files are missing "
                      "(apt-get install pybind11-dev python3-pybind11)")
endif()
if(KNEESIM_PYTHON)
  # Where `cmake --install build --component python` puts the package, relative to
  # CMAKE_INSTALL_PREFIX: with Debian's default prefix /usr/local this is
  # /usr/local/lib/python3.X/dist-packages, which Debian's python3 searches and apt
  # never writes (docs/python.md).
  set(KNEESIM_PYTHON_INSTALL_DIR
      "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages" CACHE STRING
      "Install folder of the Python package, relative to CMAKE_INSTALL_PREFIX")
  message(STATUS "kneesim: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
endif()

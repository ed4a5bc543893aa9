# Third-party dependencies, all from Debian 12 packages (tools/debian-packages.txt).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED COMPONENTS kinsol ida sunlinsoldense sunmatrixdense nvecserial)
find_package(assimp 5 REQUIRED)
find_package(CGAL 5 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
# Debian 12 ships tinyxml2 9 with a CMake config (target tinyxml2::tinyxml2).
find_package(tinyxml2 REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(KNEESIM_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
endif()

cmake_minimum_required(VERSION 3.22)
project(cairn VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks otherwise: the verifier and validator are only useful fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The CLI lands at build/cairn, where README and scripts expect it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Rebuilds (the sanitizer and fuzzing builds share most objects' sources) are much cheaper through
# ccache; it is optional and used only when installed and no launcher was chosen.
find_program(CAIRN_CCACHE ccache)
if(CAIRN_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CAIRN_CCACHE})
endif()

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
# Eigen before OMPL: OMPL's config only defines Eigen3::Eigen if it is already found.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ompl REQUIRED)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Catch2 2 REQUIRED)

# `verify --mpi` (README, "Beyond one machine"): Open MPI (Debian openmpi-bin, libopenmpi-dev).
# On by default; without MPI everything else builds and --mpi is refused with a message.
option(CAIRN_MPI "Build `cairn verify --mpi` with MPI (Open MPI)" ON)
set(CAIRN_HAVE_MPI 0)
if(CAIRN_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(CAIRN_HAVE_MPI 1)
    message(STATUS "cairn: verify --mpi is built (MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE})")
  else()
    message(WARNING "cairn: CAIRN_MPI is ON but no MPI was found (Debian: apt-get install "
                    "openmpi-bin libopenmpi-dev); building without `verify --mpi`. Configure with "
                    "-DCAIRN_MPI=OFF to build without it knowingly.")
  endif()
else()
  message(STATUS "cairn: verify --mpi is not built (CAIRN_MPI=OFF)")
endif()

# -Wno-restrict: GCC 12 reports false positives in std::string concatenation (GCC bug 105329).
add_compile_options(-Wall -Wextra -Wno-restrict)

# ---- Sanitizers and fuzzing (README, "Fuzzing and sanitizers") ------------------------------------
# CAIRN_SANITIZE builds everything with AddressSanitizer and UndefinedBehaviorSanitizer; any report
# ends the program (no recovery), so a test that trips one fails. CAIRN_FUZZ (clang only) adds the
# libFuzzer instrumentation and the fuzz_<target> binaries of tests/fuzz, sanitizers included.
option(CAIRN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAIRN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; implies the sanitizers)" OFF)
if(CAIRN_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CAIRN_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(CAIRN_SANITIZE OR CAIRN_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # A sanitizer report needs file and line in its stack trace, not variables and types: clang's
  # line tables alone cost 11-18 % less compile time than -g and half the object size.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-gline-tables-only)
  else()
    add_compile_options(-g)
  endif()
endif()
if(CAIRN_SANITIZE OR CAIRN_FUZZ)
  # -O1 after the build type's -O3: g++ took over 10 CPU minutes and 3.6 GB for the CGAL file
  # (geometry/ClearanceExact.cpp) instrumented at -O3, and clang's instrumented -O3 build of the
  # fuzzers and the unit tests took 35 CPU minutes, most of CI's budget; -O1 is also what ASan
  # and libFuzzer recommend.
  add_compile_options(-O1)
endif()
if(CAIRN_FUZZ)
  # -Wno-restrict above is GCC's; clang would warn about it on every file.
  add_compile_options(-fsanitize=fuzzer-no-link -Wno-unknown-warning-option)
endif()
enable_testing()
add_subdirectory(tests/fuzz)
# ---- end of sanitizers and fuzzing ----------------------------------------------------------------

# cairn spends its time in geometry/, verifier/ and planner/, which the build type optimizes. The
# command layer (tools/), the service layer (service/), the renderers (reports/), the Python bindings and the test programs
# orchestrate and print: in a Release build they are compiled at -O1, which costs a third less
# compile time than -O3 there (CLI11, JSON and Catch2 templates) and no measurable run time.
# Targets of those folders add CAIRN_LIGHT_OPTIMIZATION to their compile options.
if(CAIRN_SANITIZE OR CAIRN_FUZZ)
  set(CAIRN_LIGHT_OPTIMIZATION "")  # already -O1 throughout
else()
  set(CAIRN_LIGHT_OPTIMIZATION $<$<CONFIG:Release>:-O1>)
endif()

add_subdirectory(geometry)
add_subdirectory(verifier)
add_subdirectory(planner)
add_subdirectory(reports)
add_subdirectory(service)
add_subdirectory(tools)
add_subdirectory(bench)

# The Python module `cairn` (python/, README "From Python"): on by default; without pybind11 the
# rest builds and configure says why the module is missing.
option(CAIRN_PYTHON "Build the Python module cairn (pybind11)" ON)
if(CAIRN_PYTHON)
  add_subdirectory(python)
endif()

enable_testing()
add_subdirectory(tests)

# `cmake --install build --prefix P` (README, "Install"): the binary, the shape library and the
# documentation (the Python module installs itself, python/CMakeLists.txt).
include(GNUInstallDirs)
install(TARGETS cairn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY shapes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn/shapes)
install(FILES README.md docs/SPEC.md docs/rules-alg1-alg2.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/img DESTINATION ${CMAKE_INSTALL_DOCDIR})

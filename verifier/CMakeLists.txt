# Verifier: rule sets, the layered exhaustive explorer, counterexamples, replay, Promela export.
file(GLOB_RECURSE CAIRN_VERIFIER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cairn_verifier STATIC ${CAIRN_VERIFIER_SOURCES} ${PROJECT_SOURCE_DIR}/verifier/CMakeLists.txt)
set_target_properties(cairn_verifier PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(cairn_verifier PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_verifier PUBLIC cairn_geometry Threads::Threads)

# The symbolic engines (verifier/symbolic/) solve with CaDiCaL (Debian libcadical-dev: a static
# library and cadical.hpp, no CMake config).
find_library(CAIRN_CADICAL_LIBRARY NAMES cadical REQUIRED)
find_path(CAIRN_CADICAL_INCLUDE cadical.hpp REQUIRED)
target_include_directories(cairn_verifier PUBLIC ${CAIRN_CADICAL_INCLUDE})
target_link_libraries(cairn_verifier PUBLIC ${CAIRN_CADICAL_LIBRARY})

# The explorer counts attachable sites and set bits on every state: without the POPCNT
# instruction (x86-64 baseline) each count is a library call. Every x86-64 CPU since 2008 has it;
# turn this off for older ones.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mpopcnt CAIRN_COMPILER_HAS_MPOPCNT)
option(CAIRN_VERIFIER_POPCNT "Build the verifier with -mpopcnt where the compiler supports it" ON)
if(CAIRN_VERIFIER_POPCNT AND CAIRN_COMPILER_HAS_MPOPCNT)
  target_compile_options(cairn_verifier PRIVATE -mpopcnt)
endif()

# One Catch2 executable per tests/test_*.cpp, each test case a ctest test.
include(Catch)
add_library(cairn_catch_main OBJECT catch_main.cpp)
target_link_libraries(cairn_catch_main PUBLIC Catch2::Catch2)

file(GLOB CAIRN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${CAIRN_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} $<TARGET_OBJECTS:cairn_catch_main>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # The code under test is the libraries', built as configured (top-level CMakeLists.txt).
  target_compile_options(${name} PRIVATE ${CAIRN_LIGHT_OPTIMIZATION})
  target_link_libraries(${name} PRIVATE Catch2::Catch2 cairn_geometry cairn_verifier cairn_planner cairn_drops_linked cairn_reports cairn_service
                        nlohmann_json::nlohmann_json Threads::Threads)
  # Tests find the binary and the shape library through these, never through the working dir.
  target_compile_definitions(${name} PRIVATE
    CAIRN_BINARY="$<TARGET_FILE:cairn>"
    CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_dependencies(${name} cairn)
  if(name STREQUAL "test_distributed")
    # mpirun for the runs on two ranks; empty when cairn is built without MPI. Then the cases
    # tagged [mpi] are hidden in the binary and registered as disabled, so ctest reports them as
    # not run ("Not Run (Disabled)"), never as passed.
    target_compile_definitions(${name} PRIVATE CAIRN_HAVE_MPI=${CAIRN_HAVE_MPI})
    if(CAIRN_HAVE_MPI)
      target_compile_definitions(${name} PRIVATE CAIRN_MPIEXEC="${MPIEXEC_EXECUTABLE}")
      catch_discover_tests(${name} TEST_PREFIX "${name}: ")
    else()
      target_compile_definitions(${name} PRIVATE CAIRN_MPIEXEC="")
      catch_discover_tests(${name} TEST_PREFIX "${name}: " TEST_SPEC "~[mpi]")
      catch_discover_tests(${name} TEST_PREFIX "${name}: " TEST_SPEC "[mpi]" PROPERTIES DISABLED TRUE)
    endif()
  else()
    catch_discover_tests(${name} TEST_PREFIX "${name}: ")
  endif()
endforeach()

# Installing into a scratch prefix and running the installed binary.
add_test(NAME "install: cmake --install into a temporary prefix"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR})
# A report rendered by a real browser (Debian's chromium), headless; skipped (exit 77) only when
# chromium is not installed.
add_test(NAME "browser: report pages rendered by headless chromium"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:cairn> ${PROJECT_SOURCE_DIR})
set_tests_properties("browser: report pages rendered by headless chromium" PROPERTIES SKIP_RETURN_CODE 77)

# The test-only rule set (tests/rules/EastNorth.h), in its own files, built into the test that
# registers it.
target_sources(test_rule_plugin PRIVATE rules/EastNorth.cpp)

# No rule-set or algorithm name is compared outside its own files (the script says which).
add_test(NAME "lint: no rule-set or algorithm name comparisons outside their own files"
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_name_comparisons.sh ${PROJECT_SOURCE_DIR})

# The binary's module loader (tools/FeatureModule.cpp) against the drop planner's module
# (planner/CMakeLists.txt), compared with the linked planner.
target_sources(test_feature_modules PRIVATE ${PROJECT_SOURCE_DIR}/tools/FeatureModule.cpp)
target_compile_definitions(test_feature_modules PRIVATE CAIRN_MODULE_DIR="."
                           CAIRN_DROPS_MODULE_PATH="$<TARGET_FILE:cairn_drops>")
target_link_libraries(test_feature_modules PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(test_feature_modules cairn_drops)

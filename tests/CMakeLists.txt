# One Catch2 executable per tests/test_*.cpp, each test case a ctest test.
include(Catch)
add_library(cairn_catch_main OBJECT catch_main.cpp)
target_link_libraries(cairn_catch_main PUBLIC Catch2::Catch2)

file(GLOB CAIRN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${CAIRN_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} $<TARGET_OBJECTS:cairn_catch_main>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE Catch2::Catch2 cairn_geometry cairn_verifier cairn_planner cairn_reports
                        nlohmann_json::nlohmann_json Threads::Threads)
  # Tests find the binary and the shape library through these, never through the working dir.
  target_compile_definitions(${name} PRIVATE
    CAIRN_BINARY="$<TARGET_FILE:cairn>"
    CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_dependencies(${name} cairn)
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endforeach()

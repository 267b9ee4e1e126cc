# Fuzz targets (FuzzTargets.h) and their regression driver. The driver is built in every
# configuration and runs, as ordinary ctest tests, every saved finding (regressions/<target>/)
# and every seed (corpus/<target>/, and shapes/ for the shape target). The libFuzzer binaries
# fuzz_<target> exist only with CAIRN_FUZZ=ON (clang); run-fuzzers.sh drives them.
add_library(cairn_fuzz_targets STATIC FuzzTargets.cpp)
target_include_directories(cairn_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_fuzz_targets PUBLIC cairn_geometry cairn_verifier cairn_planner)

add_executable(cairn_fuzz_regress RegressionMain.cpp)
target_link_libraries(cairn_fuzz_regress PRIVATE cairn_fuzz_targets)
set_target_properties(cairn_fuzz_regress PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

set(CAIRN_FUZZ_SEEDS_shape ${PROJECT_SOURCE_DIR}/shapes)
foreach(target shape replay robot certificate checkpoint)
  # A folder appears once it holds a file (git keeps no empty folders): re-run cmake then.
  set(inputs ${CAIRN_FUZZ_SEEDS_${target}})
  foreach(folder regressions corpus)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${target})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${target})
    endif()
  endforeach()
  add_test(NAME "fuzz regressions: ${target}" COMMAND cairn_fuzz_regress ${target} ${inputs})
  set_tests_properties("fuzz regressions: ${target}" PROPERTIES TIMEOUT 120 LABELS fuzz)

  if(CAIRN_FUZZ)
    add_executable(fuzz_${target} LibFuzzerEntry.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE CAIRN_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE cairn_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
endforeach()

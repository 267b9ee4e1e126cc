# Benchmarks: built with the project, run by hand (never by ctest). Each bench_*.cpp is a program.
file(GLOB CAIRN_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${CAIRN_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_link_libraries(${name} PRIVATE cairn_geometry cairn_verifier cairn_planner cairn_drops_linked cairn_reports
                        Threads::Threads)
endforeach()

# Verifier: rule sets, the layered exhaustive explorer, counterexamples, replay, Promela export.
file(GLOB_RECURSE CAIRN_VERIFIER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cairn_verifier STATIC ${CAIRN_VERIFIER_SOURCES} ${PROJECT_SOURCE_DIR}/verifier/CMakeLists.txt)
set_target_properties(cairn_verifier PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(cairn_verifier PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_verifier PUBLIC cairn_geometry Threads::Threads)

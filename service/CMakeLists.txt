# Service: what the two front ends (the `cairn` binary of tools/, the Python module of python/) ask
# of cairn besides parsing their arguments: designs read from files, rule sets and robot
# algorithms by name, number checks, the engine choice and the symbolic and explicit verify runs,
# sweep requests, files written safely. It knows no command line (no CLI11), prints no answer and
# chooses no exit code; everything it returns is a result type that reports/ renders.
file(GLOB CAIRN_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cairn_service STATIC ${CAIRN_SERVICE_SOURCES})
target_include_directories(cairn_service PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cairn_service PRIVATE ${CAIRN_LIGHT_OPTIMIZATION})
target_link_libraries(cairn_service PUBLIC cairn_geometry cairn_verifier cairn_planner cairn_reports
                      nlohmann_json::nlohmann_json Threads::Threads)
# The checkpoint fingerprint names the cairn that wrote it.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/CheckpointFingerprint.cpp PROPERTIES
                            COMPILE_DEFINITIONS CAIRN_VERSION="${PROJECT_VERSION}")

# The `cairn` binary: every Cmd*.cpp registers one subcommand with tools/Command.h.
file(GLOB CAIRN_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Cmd*.cpp)
add_executable(cairn main.cpp CommandSupport.cpp OptionChecks.cpp OutputFile.cpp SearchProgressLine.cpp Signals.cpp Terminal.cpp ${CAIRN_COMMANDS})
target_include_directories(cairn PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn PRIVATE cairn_geometry cairn_verifier cairn_planner cairn_reports CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads)

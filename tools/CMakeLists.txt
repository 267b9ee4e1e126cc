# The `cairn` binary: every Cmd*.cpp registers one subcommand with tools/Command.h.
file(GLOB CAIRN_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Cmd*.cpp)
# What a command does besides parsing its options (loading a design, naming rule sets and
# algorithms, the symbolic engines' runs, a sweep's rule sets, writing files) is a library, so that the Python module
# (python/) calls the very functions the commands call.
list(REMOVE_ITEM CAIRN_COMMANDS ${CMAKE_CURRENT_SOURCE_DIR}/CmdVerifySymbolic.cpp)
add_library(cairn_cli STATIC CommandSupport.cpp OptionChecks.cpp OutputFile.cpp SweepSupport.cpp
            CmdVerifySymbolic.cpp)
target_include_directories(cairn_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_cli PUBLIC cairn_geometry cairn_verifier cairn_planner cairn_reports CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads)
add_executable(cairn main.cpp Signals.cpp ${CAIRN_COMMANDS})
target_link_libraries(cairn PRIVATE cairn_cli)

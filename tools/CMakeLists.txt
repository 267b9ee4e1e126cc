# The `cairn` binary: every Cmd*.cpp registers one subcommand with tools/Command.h.
file(GLOB CAIRN_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Cmd*.cpp)
# What a command does besides parsing its options (loading a design, naming rule sets and
# algorithms, the symbolic engines' runs, a sweep's rule sets, writing files, the terminal's
# colours and progress lines) is a library, so that the Python module (python/) calls the very
# functions the commands call.
list(REMOVE_ITEM CAIRN_COMMANDS ${CMAKE_CURRENT_SOURCE_DIR}/CmdVerifySymbolic.cpp)
add_library(cairn_cli STATIC BlockingIo.cpp CommandSupport.cpp OptionChecks.cpp OutputFile.cpp ResumeFile.cpp SearchProgressLine.cpp
            SweepSupport.cpp Terminal.cpp CmdVerifySymbolic.cpp)
target_include_directories(cairn_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cairn_cli PRIVATE ${CAIRN_LIGHT_OPTIMIZATION})
target_link_libraries(cairn_cli PUBLIC cairn_geometry cairn_verifier cairn_planner cairn_reports CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads)
add_executable(cairn main.cpp Mpi.cpp Signals.cpp ${CAIRN_COMMANDS})
target_link_libraries(cairn PRIVATE cairn_cli)
target_compile_options(cairn PRIVATE ${CAIRN_LIGHT_OPTIMIZATION})
target_compile_definitions(cairn PRIVATE CAIRN_VERSION="${PROJECT_VERSION}")

# `verify --mpi` (tools/Mpi.h); CAIRN_HAVE_MPI comes from the top-level CMakeLists.txt.
if(CAIRN_HAVE_MPI)
  target_link_libraries(cairn PRIVATE MPI::MPI_CXX)
endif()
target_compile_definitions(cairn PRIVATE CAIRN_HAVE_MPI=${CAIRN_HAVE_MPI})

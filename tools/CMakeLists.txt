# The `cairn` binary: every Cmd*.cpp registers one subcommand with tools/Command.h.
file(GLOB CAIRN_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Cmd*.cpp)
# What a command does besides parsing its options is the service layer (service/), which the
# Python module calls too; here are only the command line's own parts: the options and their
# CLI11 validators, the answer on stdout, the terminal's colours and progress lines, signals,
# MPI and the checkpoint file.
add_executable(cairn main.cpp Mpi.cpp Signals.cpp CommandSupport.cpp OptionChecks.cpp ResumeFile.cpp
               SearchProgressLine.cpp Terminal.cpp ${CAIRN_COMMANDS})
target_link_libraries(cairn PRIVATE cairn_service CLI11::CLI11 nlohmann_json::nlohmann_json
                      Threads::Threads)
target_compile_options(cairn PRIVATE ${CAIRN_LIGHT_OPTIMIZATION})
target_compile_definitions(cairn PRIVATE CAIRN_VERSION="${PROJECT_VERSION}")

# `verify --mpi` (tools/Mpi.h); CAIRN_HAVE_MPI comes from the top-level CMakeLists.txt.
if(CAIRN_HAVE_MPI)
  target_link_libraries(cairn PRIVATE MPI::MPI_CXX)
endif()
target_compile_definitions(cairn PRIVATE CAIRN_HAVE_MPI=${CAIRN_HAVE_MPI})

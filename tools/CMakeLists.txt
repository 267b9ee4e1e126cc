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
# The binary in the build tree and the installed one carry the same run path: the directories of
# the shared libraries it links outside the system's (Open MPI's on Debian). Otherwise CMake pads
# the build tree's run path with an empty entry, room for the install step to rewrite it in
# place, and the loader reads an empty entry as the current directory: a library file planted
# where build/cairn was started from would be loaded.
set_target_properties(cairn PROPERTIES BUILD_WITH_INSTALL_RPATH TRUE
                                       INSTALL_RPATH_USE_LINK_PATH TRUE)

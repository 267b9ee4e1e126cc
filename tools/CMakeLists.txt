# The `cairn` binary: every Cmd*.cpp registers one subcommand with tools/Command.h.
file(GLOB CAIRN_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Cmd*.cpp)
# What a command does besides parsing its options is the service layer (service/), which the
# Python module calls too; here are only the command line's own parts: the options and their
# CLI11 validators, the answer on stdout, the terminal's colours and progress lines, signals,
# MPI and the checkpoint file.
add_executable(cairn main.cpp Mpi.cpp Signals.cpp CommandSupport.cpp OptionChecks.cpp ResumeFile.cpp
               SearchProgressLine.cpp Terminal.cpp FeatureModule.cpp DropPlannerModule.cpp
               ${CAIRN_COMMANDS})
target_link_libraries(cairn PRIVATE cairn_service CLI11::CLI11 nlohmann_json::nlohmann_json
                      Threads::Threads ${CMAKE_DL_LIBS})
target_compile_options(cairn PRIVATE ${CAIRN_LIGHT_OPTIMIZATION})
target_compile_definitions(cairn PRIVATE CAIRN_VERSION="${PROJECT_VERSION}")

# Feature modules (tools/FeatureModule.h): shared objects beside the binary in the build tree and
# in CAIRN_MODULE_INSTALL_DIR under the install prefix, opened by the command that needs them, so
# that no other command loads their libraries at start-up. The binary looks for them relative to
# its own location, so the path from the binary's install folder to theirs is compiled in.
include(GNUInstallDirs)
set(CAIRN_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cairn)
file(RELATIVE_PATH CAIRN_MODULE_DIR_FROM_BIN /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${CAIRN_MODULE_INSTALL_DIR})
target_compile_definitions(cairn PRIVATE CAIRN_MODULE_DIR="${CAIRN_MODULE_DIR_FROM_BIN}"
                           CAIRN_DROPS_MODULE="$<TARGET_FILE_NAME:cairn_drops>")
# The drop planner (planner/CMakeLists.txt, planner/DropPlannerBackend.h).
add_dependencies(cairn cairn_drops)
install(TARGETS cairn_drops LIBRARY DESTINATION ${CAIRN_MODULE_INSTALL_DIR})

# `verify --mpi` (tools/Mpi.h); CAIRN_HAVE_MPI comes from the top-level CMakeLists.txt. Open MPI is
# linked only into the module cairn-mpi.so (tools/MpiBackend.h), which only --mpi opens.
if(CAIRN_HAVE_MPI)
  add_library(cairn_mpi MODULE MpiModule.cpp)
  target_include_directories(cairn_mpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(cairn_mpi PRIVATE MPI::MPI_CXX)
  target_compile_options(cairn_mpi PRIVATE -fvisibility=hidden ${CAIRN_LIGHT_OPTIMIZATION})
  if(NOT (CAIRN_SANITIZE OR CAIRN_FUZZ))  # as for cairn_drops (planner/CMakeLists.txt)
    target_link_options(cairn_mpi PRIVATE -Wl,--no-undefined)
  endif()
  # Open MPI's libraries live outside the system's folders on Debian: the module carries their
  # run path (and no empty entry, which the loader would read as the current directory).
  set_target_properties(cairn_mpi PROPERTIES PREFIX "" OUTPUT_NAME cairn-mpi
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                        BUILD_WITH_INSTALL_RPATH TRUE INSTALL_RPATH_USE_LINK_PATH TRUE)
  target_compile_definitions(cairn PRIVATE CAIRN_MPI_MODULE="$<TARGET_FILE_NAME:cairn_mpi>")
  add_dependencies(cairn cairn_mpi)
  install(TARGETS cairn_mpi LIBRARY DESTINATION ${CAIRN_MODULE_INSTALL_DIR})
endif()
target_compile_definitions(cairn PRIVATE CAIRN_HAVE_MPI=${CAIRN_HAVE_MPI})
# The binary in the build tree and the installed one carry the same run path: the directories of
# the shared libraries it links outside the system's (Open MPI's folder is the module's alone,
# above). Otherwise CMake pads the build tree's run path with an empty entry, room for the install
# step to rewrite it in place, and the loader reads an empty entry as the current directory: a
# library file planted where build/cairn was started from would be loaded.
set_target_properties(cairn PROPERTIES BUILD_WITH_INSTALL_RPATH TRUE
                                       INSTALL_RPATH_USE_LINK_PATH TRUE)

# The `cairn` binary: every Cmd*.cpp registers one subcommand with tools/Command.h.
file(GLOB CAIRN_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Cmd*.cpp)
add_executable(cairn main.cpp CommandSupport.cpp Mpi.cpp OptionChecks.cpp OutputFile.cpp Signals.cpp ${CAIRN_COMMANDS})
target_include_directories(cairn PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn PRIVATE cairn_geometry cairn_verifier cairn_planner cairn_reports CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(cairn PRIVATE CAIRN_VERSION="${PROJECT_VERSION}")

# `verify --mpi` (tools/Mpi.h): Open MPI (Debian openmpi-bin, libopenmpi-dev). On by default; a
# build without it runs everything else and refuses --mpi with a message.
option(CAIRN_MPI "Build `verify --mpi` with MPI (Open MPI)" ON)
set(CAIRN_HAVE_MPI 0)
if(CAIRN_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(CAIRN_HAVE_MPI 1)
    target_link_libraries(cairn PRIVATE MPI::MPI_CXX)
  else()
    message(WARNING "CAIRN_MPI is ON but no MPI was found (Debian: apt-get install openmpi-bin "
                    "libopenmpi-dev): cairn is built without `verify --mpi`. Configure with "
                    "-DCAIRN_MPI=OFF to silence this.")
  endif()
endif()
message(STATUS "cairn: verify --mpi ${CAIRN_HAVE_MPI} (1: with MPI, 0: without)")
target_compile_definitions(cairn PRIVATE CAIRN_HAVE_MPI=${CAIRN_HAVE_MPI})

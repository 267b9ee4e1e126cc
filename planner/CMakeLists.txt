# Planner, three packages in one library (docs/ARCHITECTURE.md):
# - the swarm: the robots' step machines (Swarm, one protocol per algorithm in protocols/, listed
#   in RobotAlgorithms), the simulator and the robot-level exhaustive verifier;
# - scheduling: construction rounds for K robots (ConstructionOrder), the partial order, build plans;
# - drops: the robot model and OMPL-planned gripper drops. OMPL is included only by
#   drops/OmplDropPlanner.cpp, behind DropPlanner.h, so nothing else pays its compile time, and it
#   is linked only where a program asks for it (below), so nothing else pays its start-up time.
file(GLOB CAIRN_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/protocols/*.cpp)
add_library(cairn_planner STATIC ${CAIRN_PLANNER_SOURCES})
target_include_directories(cairn_planner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_planner
  PUBLIC cairn_geometry cairn_verifier Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json Boost::boost)

# The OMPL drop planner (planner/DropPlannerBackend.h) reaches a program in one of two ways:
# - cairn_drops_linked, linked in: the tests, the benchmarks and the Python module;
# - the module cairn_drops (cairn-drops.so), which the `cairn` binary opens on its first drop
#   (tools/DropPlannerModule.cpp): libompl, ODE and Boost's serialization and filesystem hold
#   about two thirds of the symbol look-ups a start-up would otherwise make.
# Both compile drops/OmplDropPlanner.cpp (ccache serves the second). cairn_drops_linked is an
# object library so that its objects are always in the link, wherever a static library that
# calls DropPlanner.h comes on the link line. Debian's omplConfig.cmake defines variables, not an
# imported target.
add_library(cairn_drops_linked OBJECT drops/OmplDropPlanner.cpp drops/LinkedDropPlanner.cpp)
target_include_directories(cairn_drops_linked SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(cairn_drops_linked PUBLIC cairn_planner ${OMPL_LIBRARIES}
                      PRIVATE Boost::boost)
set_target_properties(cairn_drops_linked PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The module keeps its own copies of the planner and geometry code it calls (FootprintChecker,
# the robot model): those hold no process-wide state, and the one flag that does, the interrupt,
# comes from the caller. The static libraries' symbols stay inside it (--exclude-libs); it is
# opened RTLD_LOCAL, so nothing outside binds to what else it exports. An undefined symbol
# fails the link, not the first drop; not under the sanitizers, whose runtime only the program
# that loads the module holds (clang).
add_library(cairn_drops MODULE drops/OmplDropPlanner.cpp drops/DropPlannerEntry.cpp)
target_include_directories(cairn_drops SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(cairn_drops PRIVATE cairn_planner ${OMPL_LIBRARIES} Boost::boost)
target_link_options(cairn_drops PRIVATE -Wl,--exclude-libs,ALL)
if(NOT (CAIRN_SANITIZE OR CAIRN_FUZZ))
  target_link_options(cairn_drops PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(cairn_drops PROPERTIES PREFIX "" OUTPUT_NAME cairn-drops
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The module links the static libraries below it into a shared object: position-independent code,
# as the Python module already builds them (python/CMakeLists.txt), without semantic
# interposition so that calls inside them stay direct.
foreach(lib cairn_geometry cairn_verifier cairn_planner)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

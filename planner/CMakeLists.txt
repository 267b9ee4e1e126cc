# Planner, three packages in one library (docs/ARCHITECTURE.md):
# - the swarm: the robots' step machines (Swarm, one protocol per algorithm in protocols/, listed
#   in RobotAlgorithms), the simulator and the robot-level exhaustive verifier;
# - scheduling: construction rounds for K robots (ConstructionOrder), the partial order, build plans;
# - drops: the robot model and OMPL-planned gripper drops. OMPL is included only by
#   DropPlanner.cpp, behind DropPlanner.h, so nothing else pays its compile time.
file(GLOB CAIRN_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/protocols/*.cpp)
add_library(cairn_planner STATIC ${CAIRN_PLANNER_SOURCES})
target_include_directories(cairn_planner PUBLIC ${PROJECT_SOURCE_DIR})
# Debian's omplConfig.cmake defines variables, not an imported target.
target_include_directories(cairn_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(cairn_planner
  PUBLIC cairn_geometry cairn_verifier Eigen3::Eigen
  PRIVATE ${OMPL_LIBRARIES} nlohmann_json::nlohmann_json Boost::boost)

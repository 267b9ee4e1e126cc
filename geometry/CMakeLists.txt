# Geometry: cells, shape maps, the .shape reader and writer, design validation.
# CGAL is included only by ClearanceExact.cpp, behind Clearance.h, so nothing else pays its
# compile time.
file(GLOB CAIRN_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cairn_geometry STATIC ${CAIRN_GEOMETRY_SOURCES})
target_include_directories(cairn_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_geometry PUBLIC Boost::boost Threads::Threads PRIVATE CGAL::CGAL)
# Under the sanitizers (root CMakeLists.txt), UBSan's vptr check reports downcasts inside CGAL's
# arrangement headers (third-party code, not a defect of ours), and its reports made the exact
# clearance test hundreds of times slower. This file's own code has no polymorphic type, so
# dropping that one check here loses nothing of cairn's; every other check stays on.
if(CAIRN_SANITIZE OR CAIRN_FUZZ)
  set_source_files_properties(ClearanceExact.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

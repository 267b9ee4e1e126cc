# Geometry: cells, shape maps, the .shape reader and writer, design validation.
# CGAL is included only by ClearanceExact.cpp, behind Clearance.h, so nothing else pays its
# compile time.
file(GLOB CAIRN_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cairn_geometry STATIC ${CAIRN_GEOMETRY_SOURCES})
target_include_directories(cairn_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_geometry PUBLIC Boost::boost Threads::Threads PRIVATE CGAL::CGAL)

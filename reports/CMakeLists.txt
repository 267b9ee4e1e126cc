# Reports: one report model per result, rendered as text, JSON, SVG and HTML.
file(GLOB CAIRN_REPORTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cairn_reports STATIC ${CAIRN_REPORTS_SOURCES} ${PROJECT_SOURCE_DIR}/reports/CMakeLists.txt)
set_target_properties(cairn_reports PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(cairn_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(cairn_reports PRIVATE ${CAIRN_LIGHT_OPTIMIZATION})
target_link_libraries(cairn_reports PUBLIC cairn_geometry cairn_verifier cairn_planner nlohmann_json::nlohmann_json)

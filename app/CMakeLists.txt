# The delmesh command-line program: one file per subcommand.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(delmesh_app
  main.cpp
  common.cpp
  make_report.cpp
  cmd_make.cpp
  cmd_check.cpp
  cmd_convert.cpp
  cmd_generate.cpp
  cmd_distance.cpp
  cmd_table.cpp
  cmd_idt.cpp
  cmd_laplacian.cpp
  cmd_voronoi.cpp
  cmd_repair.cpp
  cmd_report.cpp
  report_page.cpp
  repair_report.cpp)
set_target_properties(delmesh_app PROPERTIES OUTPUT_NAME delmesh)
target_compile_definitions(delmesh_app PRIVATE DELMESH_VERSION="${PROJECT_VERSION}")
target_include_directories(delmesh_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delmesh_app PRIVATE delmesh delmesh_flags CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)
install(TARGETS delmesh_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The report page (delmesh report): web/build.mjs bundles the page's own
# JavaScript with three.js from web/node_modules ('npm ci' in web/) into a
# generated source, so that the binary needs no file at run time. Without
# node or node_modules the program is built without it and `report` says so.
option(DELMESH_REPORT_PAGE "Bundle the report page into delmesh (needs node and web/node_modules)" ON)
set(DELMESH_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
find_program(DELMESH_NODE NAMES node nodejs)
if(DELMESH_REPORT_PAGE AND DELMESH_NODE AND
   EXISTS ${DELMESH_WEB_DIR}/node_modules/three/build/three.module.js)
  file(GLOB DELMESH_WEB_SOURCES CONFIGURE_DEPENDS ${DELMESH_WEB_DIR}/src/*)
  set(page_cpp ${CMAKE_CURRENT_BINARY_DIR}/report_page_template.cpp)
  add_custom_command(
    OUTPUT ${page_cpp} ${CMAKE_CURRENT_BINARY_DIR}/report_page_template.html
    COMMAND ${DELMESH_NODE} ${DELMESH_WEB_DIR}/build.mjs ${page_cpp}
            ${CMAKE_CURRENT_BINARY_DIR}/report_page_template.html
    DEPENDS ${DELMESH_WEB_SOURCES} ${DELMESH_WEB_DIR}/build.mjs ${DELMESH_WEB_DIR}/bundle.mjs
            ${DELMESH_WEB_DIR}/node_modules/three/build/three.module.js
            ${DELMESH_WEB_DIR}/node_modules/three/build/three.core.js
            ${DELMESH_WEB_DIR}/package-lock.json
    COMMENT "Bundling the report page (web/build.mjs)"
    VERBATIM)
  target_sources(delmesh_app PRIVATE ${page_cpp})
  target_compile_definitions(delmesh_app PRIVATE DELMESH_HAVE_REPORT_PAGE)
  set(DELMESH_HAVE_REPORT_PAGE ON PARENT_SCOPE)
  message(STATUS "delmesh report: page bundled with ${DELMESH_NODE}")
else()
  set(DELMESH_HAVE_REPORT_PAGE OFF PARENT_SCOPE)
  message(STATUS "delmesh report: disabled (DELMESH_REPORT_PAGE off, or no node or no 'npm ci' in web/)")
endif()

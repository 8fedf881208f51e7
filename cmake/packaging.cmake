# The man page and the Debian package (`cpack -G DEB` in the build folder, or
# `cmake --build BUILD --target package`): one package, delmesh_<version>_<arch>.deb,
# with every install component (library, headers, CMake config, CLI, man
# page, licence and, when built with DELMESH_PYTHON, the Python module),
# installed under /usr. Included by the root CMakeLists.txt.
if(NOT PROJECT_IS_TOP_LEVEL)
  return()
endif()

# delmesh.1 from the built program's --help texts (not from a sanitized build,
# which is never packaged).
if(TARGET delmesh_app AND NOT DELMESH_SANITIZE)
  set(DELMESH_MANPAGE ${PROJECT_BINARY_DIR}/delmesh.1.gz)
  add_custom_command(OUTPUT ${DELMESH_MANPAGE}
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/manpage.sh $<TARGET_FILE:delmesh_app> ${DELMESH_MANPAGE}
    DEPENDS delmesh_app ${PROJECT_SOURCE_DIR}/scripts/manpage.sh
    COMMENT "Writing the man page delmesh.1.gz from delmesh --help"
    VERBATIM)
  add_custom_target(delmesh_manpage ALL DEPENDS ${DELMESH_MANPAGE})
  install(FILES ${DELMESH_MANPAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# CMake's --strip (and CPACK_STRIP_FILES) strips programs and shared
# libraries only; a static library keeps its symbols but drops the debug
# information, as Debian's packages do (67 MB -> a few MB in RelWithDebInfo).
get_target_property(delmesh_type delmesh TYPE)
if(delmesh_type STREQUAL STATIC_LIBRARY AND CMAKE_STRIP)
  install(CODE "if(CMAKE_INSTALL_DO_STRIP)
    execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-debug
      \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_FILE_NAME:delmesh>\")
  endif()")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME delmesh)
set(CPACK_PACKAGE_VENDOR "the delmesh authors")
set(CPACK_PACKAGE_CONTACT "the delmesh authors <delmesh@example.org>")  # placeholder
set(CPACK_PACKAGE_HOMEPAGE_URL "https://delmesh.example.org")          # placeholder
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Delaunay meshes from manifold triangle meshes (Dyer, Zhang, Moeller 2007)")
set(CPACK_PACKAGE_DESCRIPTION
    "delmesh turns a manifold triangle mesh, closed or with boundary, into a Delaunay mesh:
every interior edge locally Delaunay and every boundary edge non-obtuse, so that
the cotan Laplacian of the mesh has no negative weights. Algorithm 1 of Dyer,
Zhang and Moeller (SPM 2007) with exact predicates.

This package holds the command-line program delmesh, the C++20 library
(static, with its headers and CMake package: find_package(delmesh)) and,
when built with it, the Python module.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # delmesh_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The shared libraries the program and the Python module link (libtbb12,
# libgmp10, libfmt9, libstdc++6, ...), as dpkg-shlibdeps finds them.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Linking the static library from find_package(delmesh) needs these; the
# program does not.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libeigen3-dev, libfmt-dev, libtbb-dev, libgmp-dev")
set(CPACK_DEBIAN_PACKAGE_DEPENDS "")
# `delmesh render` draws the report page in a headless Chromium.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "chromium")
if(DELMESH_PYTHON)
  if(DELMESH_PYTHON_INSTALL_DIR AND IS_ABSOLUTE "${DELMESH_PYTHON_INSTALL_DIR}")
    message(WARNING "DELMESH_PYTHON_INSTALL_DIR should be relative to the install prefix "
                    "(lib/python3/dist-packages) for the package to hold the module")
  endif()
  # The extension module is built for one Python minor version.
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_FOUND)
    math(EXPR next_minor "${Python3_VERSION_MINOR} + 1")
    set(python_dep "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${next_minor})")
  else()
    set(python_dep python3)
  endif()
  # As pyproject.toml says: numpy and scipy (the matrices), meshio optional.
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "${python_dep}, python3-numpy, python3-scipy")
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-meshio, chromium")
endif()

include(CPack)

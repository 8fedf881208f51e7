# The Python module: a compiled extension (_delmesh) inside the package
# delmesh, assembled in ${CMAKE_BINARY_DIR}/python/delmesh so that
# PYTHONPATH=build/python finds it before any install.

# Debian's interpreter, the one Debian's numpy, scipy and pybind11 belong to
# (another python3 earlier on PATH, e.g. pyenv's, has none of them).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(DELMESH_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/delmesh)

pybind11_add_module(delmesh_python MODULE
  src/module.cpp src/convert.cpp src/run.cpp src/operators.cpp src/io.cpp src/repair.cpp)
target_link_libraries(delmesh_python PRIVATE delmesh delmesh_flags fmt::fmt)
target_compile_definitions(delmesh_python PRIVATE DELMESH_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(delmesh_python PROPERTIES
  OUTPUT_NAME _delmesh
  LIBRARY_OUTPUT_DIRECTORY ${DELMESH_PYTHON_PACKAGE_DIR})
# pybind11's headers are not -Wshadow/-Wconversion clean.
target_compile_options(delmesh_python PRIVATE -Wno-shadow -Wno-conversion)

# The pure-Python part, copied next to the extension at build time.
set(delmesh_python_files __init__.py _meshio.py __init__.pyi py.typed)
set(delmesh_python_outputs "")
foreach(f IN LISTS delmesh_python_files)
  add_custom_command(OUTPUT ${DELMESH_PYTHON_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/delmesh/${f}
            ${DELMESH_PYTHON_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/delmesh/${f})
  list(APPEND delmesh_python_outputs ${DELMESH_PYTHON_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(delmesh_python_files ALL DEPENDS ${delmesh_python_outputs})
add_dependencies(delmesh_python delmesh_python_files)

# Debian's layout below the prefix (/usr: dist-packages of every python3).
set(DELMESH_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the package delmesh/ goes, relative to the install prefix")
install(TARGETS delmesh_python LIBRARY DESTINATION ${DELMESH_PYTHON_INSTALL_DIR}/delmesh
        COMPONENT python)
foreach(f IN LISTS delmesh_python_files)
  install(FILES delmesh/${f} DESTINATION ${DELMESH_PYTHON_INSTALL_DIR}/delmesh COMPONENT python)
endforeach()

# The C++ side of bench/python_overhead.py (the library call on arrays).
add_executable(delmesh_arrays_make ${PROJECT_SOURCE_DIR}/bench/arrays_make.cpp)
target_link_libraries(delmesh_arrays_make PRIVATE delmesh delmesh_flags)

# The Python module `cairn` (README, "From Python"): the extension _cairn (pybind11) wrapping the
# functions of the service layer (service/) that the commands of tools/ call too, and the package
# python/cairn/ around it, laid out in build/python/ so that PYTHONPATH=build/python finds it. It
# links no command line (CLI11) and includes nothing from tools/.

# Debian's pybind11-dev, python3-dev, python3-numpy and python3-pytest belong to /usr/bin/python3;
# another python3 earlier on PATH (pyenv, a virtualenv) would miss them. -DPython3_EXECUTABLE=...
# chooses another interpreter.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(WARNING "CAIRN_PYTHON: no Python 3 interpreter with its development headers "
                  "(Debian: apt-get install python3-dev); the Python module is NOT built")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "CAIRN_PYTHON: pybind11 not found (Debian: apt-get install pybind11-dev); the "
                  "Python module is NOT built (-DCAIRN_PYTHON=OFF silences this)")
  return()
endif()
message(STATUS "CAIRN_PYTHON: building the module for ${Python3_EXECUTABLE} "
               "(Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

# The libraries go into a shared object: position-independent code (their thread_local caches
# need it), without semantic interposition so that calls inside them stay as direct as in the
# executable's PIE build.
foreach(lib cairn_geometry cairn_verifier cairn_planner cairn_reports cairn_service)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

set(CAIRN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
# NO_EXTRAS: no link-time optimisation of the whole module (CI's time budget).
pybind11_add_module(_cairn MODULE NO_EXTRAS cairn_module.cpp)
# The drop planner linked in (planner/CMakeLists.txt): an import pays OMPL's libraries either way,
# and the module then needs no path to a second shared object.
target_link_libraries(_cairn PRIVATE cairn_service cairn_drops_linked)
target_compile_options(_cairn PRIVATE ${CAIRN_LIGHT_OPTIMIZATION})
target_compile_definitions(_cairn PRIVATE CAIRN_VERSION="${PROJECT_VERSION}")
# Only PyInit__cairn leaves the module: the static libraries' symbols (and CaDiCaL's, built as
# position-independent executable code) stay inside it.
target_link_options(_cairn PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(_cairn PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CAIRN_PYTHON_DIR}/cairn)

file(GLOB CAIRN_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cairn/*.py)
foreach(src ${CAIRN_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  configure_file(${src} ${CAIRN_PYTHON_DIR}/cairn/${name} COPYONLY)
endforeach()

# Where the package goes under the install prefix: the interpreter's own platlib relative to its
# prefix, so that `--prefix /usr/local` lands on its sys.path. Debian's default scheme
# (posix_local) adds "local/" for prefix /usr; under any prefix P the interpreter looks in
# P/lib/python3.X/dist-packages.
if(NOT CAIRN_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c [=[
import os, sysconfig
scheme = sysconfig.get_default_scheme() if hasattr(sysconfig, 'get_default_scheme') else None
path = sysconfig.get_path('platlib', scheme, vars={'base': '/P', 'platbase': '/P'})
rel = os.path.relpath(path, '/P')
if scheme == 'posix_local' and rel.startswith('local' + os.sep):
    rel = rel[len('local' + os.sep):]
print(rel, end='')
]=]
    OUTPUT_VARIABLE CAIRN_PYTHON_PLATLIB RESULT_VARIABLE status)
  if(NOT status EQUAL 0 OR CAIRN_PYTHON_PLATLIB STREQUAL "")
    set(CAIRN_PYTHON_PLATLIB lib/python3/dist-packages)
  endif()
  set(CAIRN_PYTHON_INSTALL_DIR ${CAIRN_PYTHON_PLATLIB} CACHE STRING
      "Where the Python package cairn is installed, relative to the install prefix")
endif()
install(TARGETS _cairn LIBRARY DESTINATION ${CAIRN_PYTHON_INSTALL_DIR}/cairn)
install(FILES ${CAIRN_PYTHON_SOURCES} DESTINATION ${CAIRN_PYTHON_INSTALL_DIR}/cairn)

# The pytest suite (python/tests/) against this build's module and binary, and the example of
# examples/.
add_test(NAME "python: pytest python/tests"
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties("python: pytest python/tests" PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CAIRN_PYTHON_DIR};CAIRN_BINARY=$<TARGET_FILE:cairn>;CAIRN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300)

# The Python package `facet` (pybind11): numpy in, numpy out, over the same library entry
# functions as the CLI. Built into ${PROJECT_BINARY_DIR}/python/facet (import path: build/python).
# Debian's numpy, pybind11 and pytest belong to the system interpreter; prefer it over others on
# the PATH (pyenv, conda) unless one is named with -DPython3_EXECUTABLE=...
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

file(GLOB FACET_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_facet ${FACET_PYTHON_SOURCES})
get_property(FACET_MODULES GLOBAL PROPERTY FACET_MODULES)
set(module_targets facet_core)
foreach(module ${FACET_MODULES})
  list(APPEND module_targets facet_${module})
endforeach()
target_link_libraries(_facet PRIVATE ${module_targets} facet_warnings)
target_compile_definitions(_facet PRIVATE FACET_VERSION="${PROJECT_VERSION}")
set(FACET_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/facet)
set_target_properties(_facet PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FACET_PYTHON_DIR})

# The pure-Python part of the package, copied next to the extension on every build.
file(GLOB FACET_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/facet/*.py)
add_custom_command(TARGET _facet POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${FACET_PYTHON_FILES} ${FACET_PYTHON_DIR}
  COMMENT "facet python package -> ${FACET_PYTHON_DIR}")
set_property(GLOBAL PROPERTY FACET_PYTHON_EXECUTABLE ${Python3_EXECUTABLE})

if(FACET_BUILD_TESTS)
  # pytest over python/tests, labelled `unit` so `make test` runs it with the C++ unit tests.
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS unit
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FACET_CLI=$<TARGET_FILE:facet>;FACET_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data")
endif()
if(FACET_BUILD_TESTS)
  # pip install --no-build-isolation of the tree into a fresh venv, offline, reusing this build
  # folder (setup.py's FACET_BUILD_DIR), then `import facet` from outside the tree.
  add_test(NAME python_install
           COMMAND ${CMAKE_COMMAND} -E env FACET_BUILD_DIR=${PROJECT_BINARY_DIR}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_check.sh ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_install PROPERTIES LABELS unit TIMEOUT 300)
endif()

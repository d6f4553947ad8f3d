# python/CMakeLists.txt - the Python package delayswarm (docs/python.md): the extension
# delayswarm._core over the shared library, the pure-Python modules next to it in
# build/python/delayswarm (importable with PYTHONPATH=build/python), an install rule into the
# interpreter's site-packages and one ctest test that runs python/tests with pytest.
# -DDS_PYTHON=OFF skips it; by default it is built when Python 3 with NumPy is found.

# Debian's NumPy, h5py and pytest are built for the system interpreter, not for any python3
# earlier on PATH (pyenv shims): prefer /usr/bin/python3 unless one is named.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
set(DS_PYTHON_FOUND OFF)
if(Python3_Interpreter_FOUND AND Python3_Development.Module_FOUND AND Python3_NumPy_FOUND)
  set(DS_PYTHON_FOUND ON)
endif()
# Off by default in sanitizer and fuzzing builds: an instrumented extension cannot be loaded
# into an uninstrumented interpreter.
set(DS_PYTHON_DEFAULT ${DS_PYTHON_FOUND})
if(DS_SANITIZE OR DS_FUZZ)
  set(DS_PYTHON_DEFAULT OFF)
endif()
option(DS_PYTHON "Build the Python package delayswarm (python/)" ${DS_PYTHON_DEFAULT})
if(NOT DS_PYTHON)
  return()
endif()
if(NOT DS_PYTHON_FOUND)
  message(FATAL_ERROR "DS_PYTHON=ON needs Python 3 with its headers and NumPy "
                      "(Debian: python3-dev python3-numpy)")
endif()
include(GNUInstallDirs)

set(DS_PY_OUT ${CMAKE_BINARY_DIR}/python/delayswarm)
Python3_add_library(_core MODULE WITH_SOABI ${CMAKE_CURRENT_SOURCE_DIR}/delayswarm/_core.c)
target_link_libraries(_core PRIVATE delayswarm Python3::NumPy)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DS_PY_OUT}
                      C_VISIBILITY_PRESET hidden
                      INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")

# The pure-Python files, copied at build time (so an edit needs no reconfigure).
file(GLOB DS_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/delayswarm/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/delayswarm/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/delayswarm/py.typed)
set(DS_PY_COPIES "")
foreach(f ${DS_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${DS_PY_OUT}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${DS_PY_OUT}/${name}
                     DEPENDS ${f} VERBATIM)
  list(APPEND DS_PY_COPIES ${DS_PY_OUT}/${name})
endforeach()
add_custom_target(delayswarm_python ALL DEPENDS ${DS_PY_COPIES} _core)

# Relative to the install prefix, so that --prefix and DESTDIR work: /usr/local/lib/python3.X/
# dist-packages (prefix /usr/local) and /usr/lib/python3.X/dist-packages are both on Debian's
# sys.path. -DDS_PYTHON_INSTALL_DIR=${Python3_SITEARCH} for the interpreter's own directory.
set(DS_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE PATH
    "Where the delayswarm package is installed (relative: under CMAKE_INSTALL_PREFIX)")
install(TARGETS _core LIBRARY DESTINATION ${DS_PYTHON_INSTALL_DIR}/delayswarm)
install(FILES ${DS_PY_FILES} DESTINATION ${DS_PYTHON_INSTALL_DIR}/delayswarm)

# One test: the pytest suite against the build tree (docs/python.md, "Tests").
add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
         ${CMAKE_CURRENT_SOURCE_DIR}/tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(python PROPERTIES TIMEOUT 900 ENVIRONMENT
                     "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DS_CLI=${CMAKE_BINARY_DIR}/delayswarm;DS_BUILD_DIR=${CMAKE_BINARY_DIR};DS_SOURCE_DIR=${CMAKE_SOURCE_DIR}")

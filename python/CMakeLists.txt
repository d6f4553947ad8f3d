# SPDX-License-Identifier: BSD-3-Clause
# python/CMakeLists.txt - the Python package delayswarm (docs/python.md): the extension
# delayswarm._core over the shared library, the pure-Python modules next to it in
# build/python/delayswarm (importable with PYTHONPATH=build/python), install rules into Debian's
# Python directories (below) and one ctest test that runs python/tests with pytest.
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
                      C_VISIBILITY_PRESET hidden)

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

# Where the package goes. Empty (the default): chosen at install time from the prefix given to
# `cmake --install` (or CPack's /usr), so that one build serves both:
#   prefix /usr          lib/python3/dist-packages      Debian's directory for packaged modules
#                                                       (the .deb's; on sys.path)
#   any other prefix P   lib/python3.X/dist-packages    on Debian's sys.path for P = /usr/local;
#                                                       elsewhere PYTHONPATH=P/lib/python3.X/dist-packages
# A path (relative: under the prefix) overrides it, e.g. -DDS_PYTHON_INSTALL_DIR=${Python3_SITEARCH}.
set(DS_PYTHON_INSTALL_DIR "" CACHE PATH
    "Where the delayswarm package is installed (relative: under the prefix; empty: lib/python3/dist-packages under /usr, lib/python3.X/dist-packages under any other prefix)")
set(DS_PY_VERSIONED "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
if(DS_PYTHON_INSTALL_DIR STREQUAL "")
  # Evaluated by the install script (cmake_install.cmake), where CMAKE_INSTALL_PREFIX is the
  # prefix of this installation; the destinations below refer to it as \${DS_PY_SITE}.
  install(CODE "
    if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
      set(DS_PY_SITE lib/python3/dist-packages)
    else()
      set(DS_PY_SITE ${DS_PY_VERSIONED})
    endif()
  ")
  set(DS_PY_DEST "\${DS_PY_SITE}/delayswarm")
  set(DS_PY_RPATH_FROM "lib/python3/dist-packages/delayswarm") # both choices: the same depth
else()
  set(DS_PY_DEST "${DS_PYTHON_INSTALL_DIR}/delayswarm")
  set(DS_PY_RPATH_FROM "${DS_PY_DEST}")
endif()
# The extension finds libdelayswarm.so.0 relative to itself ($ORIGIN/../../.. for lib), so the
# installed tree works at any prefix, moved or under DESTDIR; absolute only where one of the two
# directories is.
if(IS_ABSOLUTE "${DS_PY_RPATH_FROM}" OR IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(DS_PY_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")
else()
  file(RELATIVE_PATH DS_PY_REL "/p/${DS_PY_RPATH_FROM}" "/p/${CMAKE_INSTALL_LIBDIR}")
  string(REGEX REPLACE "/$" "" DS_PY_REL "${DS_PY_REL}")
  set(DS_PY_RPATH "$ORIGIN/${DS_PY_REL}")
endif()
set_target_properties(_core PROPERTIES INSTALL_RPATH "${DS_PY_RPATH}")
install(TARGETS _core LIBRARY DESTINATION "${DS_PY_DEST}")
install(FILES ${DS_PY_FILES} DESTINATION "${DS_PY_DEST}")
# The .deb: the extension's own libraries come from dpkg-shlibdeps; the interpreter it is built
# for (its ABI tag, cpython-3X) and NumPy it is compiled against (package.cmake adds these to
# Depends). NumPy as Debian's dh_numpy3 gives it, from /usr/share/numpy3/versions: the first
# version of the C API used and the ABI's virtual package (python3-numpy-abi9 in Debian 12).
math(EXPR DS_PY_NEXT_MINOR "${Python3_VERSION_MINOR} + 1")
set(DS_PY_NUMPY_DEPENDS "python3-numpy")
if(EXISTS /usr/share/numpy3/versions)
  file(STRINGS /usr/share/numpy3/versions DS_NUMPY_ABI REGEX "^abi [0-9]+")
  file(STRINGS /usr/share/numpy3/versions DS_NUMPY_MIN REGEX "^api-min-version ")
  string(REGEX REPLACE "^abi " "" DS_NUMPY_ABI "${DS_NUMPY_ABI}")
  string(REGEX REPLACE "^api-min-version " "" DS_NUMPY_MIN "${DS_NUMPY_MIN}")
  if(DS_NUMPY_ABI AND DS_NUMPY_MIN)
    set(DS_PY_NUMPY_DEPENDS "python3-numpy (>= ${DS_NUMPY_MIN}), python3-numpy-abi${DS_NUMPY_ABI}")
  endif()
endif()
set(DS_PYTHON_DEB_DEPENDS
    "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${DS_PY_NEXT_MINOR}), ${DS_PY_NUMPY_DEPENDS}"
    PARENT_SCOPE)

# One test: the pytest suite against the build tree (docs/python.md, "Tests").
add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
         ${CMAKE_CURRENT_SOURCE_DIR}/tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(python PROPERTIES TIMEOUT 900 ENVIRONMENT
                     "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DS_CLI=${CMAKE_BINARY_DIR}/delayswarm;DS_BUILD_DIR=${CMAKE_BINARY_DIR};DS_SOURCE_DIR=${CMAKE_SOURCE_DIR}")

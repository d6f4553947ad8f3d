# SPDX-License-Identifier: BSD-3-Clause
# package.cmake - the Debian package: `cpack -G DEB` in the build folder (or --config
# build/CPackConfig.cmake) writes delayswarm_VERSION_ARCH.deb with everything install.cmake
# installs, under /usr (the Python package in /usr/lib/python3/dist-packages/delayswarm). Its
# run-time dependencies are computed by dpkg-shlibdeps (dpkg-dev) from the installed library,
# executable and Python extension, plus what is used at run time without being linked: PLplot's
# cairo driver (every PNG/SVG/PDF figure), ffmpeg (the movie), and the Python interpreter and
# NumPy of the extension (python/CMakeLists.txt, DS_PYTHON_DEB_DEPENDS). The -dev packages
# whose pkg-config files delayswarm.pc requires (Requires.private) and whose targets the CMake
# package's delayswarm::static uses are recommended: building against the library needs them.
# Debian Policy's parts: /usr/share/doc/delayswarm/copyright (machine-readable, install.cmake),
# changelog.gz and the man page gzip-compressed (cmake/deb-prebuild.cmake, on the staged tree).
# scripts/check-deb.sh builds, inspects, installs, uses and removes the package.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME delayswarm)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "delayswarm")
set(CPACK_PACKAGE_CONTACT "${DS_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION
    "A C11 library and command-line tool that integrates the swarm delay differential\n\
equations of Lindley, Mier-y-Teran-Romero and Schwartz (random delayed attraction\n\
between self-propelled agents), runs Monte Carlo sweeps over parameters and delay\n\
realisations, continuation runs and the mean-field analysis (Hopf and pitchfork\n\
curves, stability), writes H5MD trajectories and draws the paper's figures.\n\
Shared and static libraries, headers, pkg-config and CMake files, the\n\
delayswarm command with its man page and bash completion.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT) # delayswarm_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${DS_PACKAGE_MAINTAINER}")
if(DS_PACKAGE_HOMEPAGE) # none until the project has a public home (cmake/install.cmake)
  set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${DS_PACKAGE_HOMEPAGE}")
endif()
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "plplot-driver-cairo, ffmpeg")
# The Python package (python/CMakeLists.txt) in /usr/lib/python3/dist-packages/delayswarm: the
# interpreter of its ABI and NumPy, which dpkg-shlibdeps cannot see (nothing links them).
# Its prerm removes the __pycache__ an import as root leaves there (cmake/debian/prerm).
if(DS_PYTHON_DEB_DEPENDS)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", ${DS_PYTHON_DEB_DEPENDS}")
  set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_SOURCE_DIR}/cmake/debian/prerm)
  set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libhdf5-dev, libplplot-dev, libcerf-dev, liblapacke-dev, pkg-config")
set(CPACK_STRIP_FILES ON)
# The man page gzip-compressed and the upstream changelog, in the staged tree (Debian Policy 12.1
# and 12.7; cmake --install keeps the page plain). The copyright file: cmake/install.cmake.
set(CPACK_PRE_BUILD_SCRIPTS ${CMAKE_SOURCE_DIR}/cmake/deb-prebuild.cmake)
set(CPACK_DS_SOURCE_DIR ${CMAKE_SOURCE_DIR})
include(CPack)

# SPDX-License-Identifier: BSD-3-Clause
# deb-prebuild.cmake - run by `cpack -G DEB` (CPACK_PRE_BUILD_SCRIPTS, cmake/package.cmake) on
# the staged tree, before the package is made, for what Debian Policy asks of a binary package
# and `cmake --install` need not do: the man page compressed (Policy 12.1: gzip -9n, so that the
# bytes depend on the page only) and the upstream changelog as
# /usr/share/doc/delayswarm/changelog.gz (Policy 12.7). The copyright file is installed by
# cmake/install.cmake. A staged tree without the man page is an error: the package would lack it.
file(GLOB_RECURSE ds_man "${CPACK_TEMPORARY_INSTALL_DIRECTORY}/*/share/man/man1/delayswarm.1")
if(NOT ds_man)
  message(FATAL_ERROR "deb-prebuild: no share/man/man1/delayswarm.1 under "
                      "${CPACK_TEMPORARY_INSTALL_DIRECTORY}")
endif()
foreach(page ${ds_man})
  execute_process(COMMAND gzip -9nf "${page}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deb-prebuild: gzip -9n ${page} failed (${rc})")
  endif()
  # The upstream changelog beside the copyright file of the same tree.
  get_filename_component(share "${page}" DIRECTORY)
  get_filename_component(share "${share}/../.." ABSOLUTE)
  set(doc "${share}/doc/delayswarm")
  file(MAKE_DIRECTORY "${doc}")
  configure_file("${CPACK_DS_SOURCE_DIR}/CHANGELOG.md" "${doc}/changelog" COPYONLY)
  execute_process(COMMAND gzip -9nf "${doc}/changelog" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deb-prebuild: gzip -9n ${doc}/changelog failed (${rc})")
  endif()
endforeach()

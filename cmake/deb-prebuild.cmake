# SPDX-License-Identifier: BSD-3-Clause
# deb-prebuild.cmake - run by `cpack -G DEB` (CPACK_PRE_BUILD_SCRIPTS, cmake/package.cmake) on
# the staged tree, before the package is made, for what Debian Policy asks of a binary package
# and `cmake --install` need not do: the man page compressed (Policy 12.1: gzip -9n, so that the
# bytes depend on the page only; a build with -DDS_DOCS=OFF has none) and the upstream changelog
# as /usr/share/doc/delayswarm/changelog.gz (Policy 12.7), beside the copyright file that
# cmake/install.cmake installs (a staged tree without it is an error).
function(ds_gzip file)
  execute_process(COMMAND gzip -9nf "${file}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deb-prebuild: gzip -9n ${file} failed (${rc})")
  endif()
endfunction()

file(GLOB_RECURSE ds_man "${CPACK_TEMPORARY_INSTALL_DIRECTORY}/*/share/man/man1/delayswarm.1")
foreach(page ${ds_man})
  ds_gzip("${page}")
endforeach()
file(GLOB_RECURSE ds_copyright "${CPACK_TEMPORARY_INSTALL_DIRECTORY}/*/share/doc/delayswarm/copyright")
if(NOT ds_copyright)
  message(FATAL_ERROR "deb-prebuild: no share/doc/delayswarm/copyright under "
                      "${CPACK_TEMPORARY_INSTALL_DIRECTORY}")
endif()
foreach(copyright ${ds_copyright})
  get_filename_component(doc "${copyright}" DIRECTORY)
  configure_file("${CPACK_DS_SOURCE_DIR}/CHANGELOG.md" "${doc}/changelog" COPYONLY)
  ds_gzip("${doc}/changelog")
endforeach()

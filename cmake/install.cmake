# Install rules and the Debian package (scripts/package).
#   cmake --install BUILD [--prefix P]  installs P/bin/envbake (kernels embedded), its OpenImageIO module in
#                                       P/<libdir>/envbake, the example job files in
#                                       P/share/envbake/configs and the documentation in P/share/doc/envbake
#                                       (README.md and docs/).
#   cpack (from BUILD)                  builds envbake_<version>_amd64.deb, its run-time dependencies declared.
include(GNUInstallDirs)
install(TARGETS envbake RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS envbake_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/envbake)  # host/io/oiio_reader.h
install(FILES configs/demo.yaml configs/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/envbake/configs)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md")  # README's links hold

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME envbake)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "bakes HDR environment maps into image-based-lighting assets (OpenCL)")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "envbake turns an HDR environment map into a GGX-prefiltered specular cube mip chain, an irradiance cube and SH9, "
    "the split-sum DFG table and importance-sampling CDFs, checked against a CPU reference, with a manifest.json "
    "that says what every file holds.")
set(CPACK_PACKAGE_CONTACT "envbake maintainers <envbake@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # envbake_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
# The shared libraries the binary links (OpenImageIO, OpenEXR, yaml-cpp, the OpenCL loader, libssl, ...) come
# from dpkg-shlibdeps; an OpenCL driver is a run-time choice, so any ICD will do, PoCL first.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "pocl-opencl-icd | opencl-icd")
include(CPack)

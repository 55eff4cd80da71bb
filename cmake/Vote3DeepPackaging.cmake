# Packaging: the pkg-config file and the Debian package.
#
# pcl_vote3deep.pc: Cflags and Libs of every module library (shared: their private
# dependencies -- Embree, MPI, libpng, zlib -- come with the libraries themselves).
#
# `cpack -G DEB` in the build folder: one package, pcl-vote3deep, for /usr, with the libraries
# (versioned SONAMEs), headers, CMake package config, pkg-config file, apps and bundled models.
# Run-time dependencies come from dpkg-shlibdeps; the headers' and config's (PCL, Eigen,
# nlohmann-json, Boost) are listed.  Test: deb_package (test/install).

# ---- pkg-config ---------------------------------------------------------------------------
file(RELATIVE_PATH VOTE3DEEP_PC_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig
     ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" VOTE3DEEP_PC_PREFIX "${VOTE3DEEP_PC_PREFIX}")
set(VOTE3DEEP_PC_LIBS "")
foreach(tgt IN LISTS VOTE3DEEP_MODULE_TARGETS)  # a module links the ones before it: reversed
  set(VOTE3DEEP_PC_LIBS "-l${tgt} ${VOTE3DEEP_PC_LIBS}")
endforeach()
string(STRIP "${VOTE3DEEP_PC_LIBS}" VOTE3DEEP_PC_LIBS)
configure_file(${CMAKE_CURRENT_LIST_DIR}/pcl_vote3deep.pc.in
               ${PROJECT_BINARY_DIR}/pcl_vote3deep.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pcl_vote3deep.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- Debian package -----------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pcl-vote3deep)
set(CPACK_PACKAGE_VENDOR pcl_vote3deep)
set(CPACK_PACKAGE_CONTACT "pcl_vote3deep maintainers <pcl_vote3deep@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Vote3Deep 3D object detector for LiDAR point clouds: PCL-style library, apps, models")
set(CPACK_PACKAGE_DESCRIPTION
    "Sparse voting convolutional networks (Vote3Deep) detecting cars, pedestrians and cyclists as oriented 3D boxes in point clouds. Libraries, headers, CMake and pkg-config files, the vote3deep_* command-line apps and the bundled models (trained on simulated KITTI-like frames).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libpcl-dev (>= 1.13), libeigen3-dev (>= 3.4), nlohmann-json3-dev (>= 3.10), libboost-dev (>= 1.74), libpng-dev, zlib1g-dev")
include(CPack)

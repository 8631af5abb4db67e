# Install rules and the Debian package (docs/architecture.md#install).
#   cmake --install BUILD [--prefix P]   P/bin/abslam, P/share/abslam/{scenes,scenarios},
#                                        P/share/doc/abslam (README and docs/)
#   cd BUILD && cpack -G DEB             abslam_<version>_amd64.deb, installing under /usr
# An installed abslam finds its scenes under P/share/abslam/scenes from its own folder
# (tools/abslam/scene_paths.h), so it needs no source tree.
include(GNUInstallDirs)

install(TARGETS abslam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/abslam/scenes)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/abslam/scenarios)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
        FILES_MATCHING PATTERN "*.md")

set(CPACK_PACKAGE_NAME abslam)
set(CPACK_PACKAGE_VENDOR "ORB-SLAM3AB harness")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "monocular ORB-SLAM with optical-flow matching, a bumpy-road simulator and its evaluation")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "abslam generates rendered camera sequences of a car or robot driving over speed bumps "
       "and rough roads (with exact ground truth), runs an ORB-SLAM3-style monocular SLAM on "
       "them with and without optical-flow inter-frame matching, and evaluates, "
       "regression-tests and stress-tests both modes (evo-compatible ATE and RPE).")
set(CPACK_PACKAGE_CONTACT "abslam maintainers <abslam@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The run-time library packages come from the linked shared libraries (dpkg-shlibdeps, part of
# dpkg-dev, which build-essential pulls in).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)

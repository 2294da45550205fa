# Debian package of the appliance (CPack DEB): programs, systemd units, sysusers.d and
# tmpfiles.d entries, the CAN .network, udev rules, the default configuration and the
# self-test data. `cpack --config build/<preset>/CPackConfig.cmake` in a configured
# build tree (host: amd64, cross-aarch64: arm64, cross-armhf: armhf), or
# `cmake --build build/<preset> --target package`.

set(ST_PKG_DATA ${CMAKE_INSTALL_DATADIR}/stereotrack)

install(FILES ${PROJECT_SOURCE_DIR}/systemd/stereotrackd.service
        DESTINATION lib/systemd/system COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/stereotrack.sysusers.conf
        DESTINATION lib/sysusers.d RENAME stereotrack.conf COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/stereotrack.tmpfiles.conf
        DESTINATION lib/tmpfiles.d RENAME stereotrack.conf COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/80-can0.network
        DESTINATION lib/systemd/network RENAME 80-stereotrack-can0.network COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/board/common/70-stereotrack-cameras.rules
        DESTINATION lib/udev/rules.d COMPONENT runtime)
# The default configuration is the self-test (built-in test pattern cameras), so that a
# fresh install runs; a board profile from /usr/share/stereotrack/board replaces it.
install(FILES ${PROJECT_SOURCE_DIR}/board/common/stereotrackd.toml
        DESTINATION /etc/stereotrack COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/tests/app/selftest/rig.yml
        DESTINATION /etc/stereotrack RENAME calibration.yml COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/board/ DESTINATION ${ST_PKG_DATA}/board COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/tests/app/selftest/rig.yml
        DESTINATION ${ST_PKG_DATA}/selftest COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

# Debian architecture of the target
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(ST_DEB_ARCH arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(ST_DEB_ARCH armhf)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(ST_DEB_ARCH amd64)
else()
  set(ST_DEB_ARCH ${CMAKE_SYSTEM_PROCESSOR})
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME stereotrack)
set(CPACK_PACKAGE_VENDOR "stereotrack")
set(CPACK_PACKAGE_CONTACT "stereotrack maintainers <stereotrack@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Stereo colour-target tracking appliance (service and tools)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${ST_DEB_ARCH})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Library dependencies from the binaries (dpkg-shlibdeps; for a cross build it reads the
# :arm64/:armhf packages installed through multiarch).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/packaging/conffiles
    ${PROJECT_SOURCE_DIR}/packaging/postinst
    ${PROJECT_SOURCE_DIR}/packaging/prerm
    ${PROJECT_SOURCE_DIR}/packaging/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# only what is installed for the product: tests and benchmarks install nothing
set(CPACK_STRIP_FILES ON)
include(CPack)

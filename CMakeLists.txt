cmake_minimum_required(VERSION 3.25)
project(sabci VERSION 0.1.0 DESCRIPTION "Semi-autonomous motor-imagery BCI experiment console" LANGUAGES CXX)

option(SABCI_BUILD_GUI "Build the Qt console (sabci) and its ui library" ON)
option(SABCI_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SABCI_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(SABCI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/SabciWarnings.cmake)
if(SABCI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where a binary looks for resources/ and protocols/ (see core/src/common/paths.cpp):
# $SABCI_DATA_DIR, then <exe>/../share/sabci (installed), then this source tree.
set(SABCI_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/sabci")

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_subdirectory(core)
add_subdirectory(app/cli)
if(SABCI_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts Multimedia Svg Test)
  set(CMAKE_AUTOMOC ON)
  set(CMAKE_AUTORCC ON)
  add_subdirectory(ui)
  add_subdirectory(app/console)
endif()

if(SABCI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SABCI_BUILD_BENCH)
  add_subdirectory(bench)
endif()

install(DIRECTORY resources/ DESTINATION ${SABCI_INSTALL_DATADIR}/resources
        PATTERN "*.qrc" EXCLUDE)
install(DIRECTORY protocols/ DESTINATION ${SABCI_INSTALL_DATADIR}/protocols)
include(packaging/CPackConfig.cmake)

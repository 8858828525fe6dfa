# libsabci_core: everything that computes, no Qt. Linked by sabci, sabci-cli, tests and benchmarks.
file(GLOB_RECURSE SABCI_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sabci_core STATIC ${SABCI_CORE_SOURCES})
add_library(sabci::core ALIAS sabci_core)
target_include_directories(sabci_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# libbiosig (EDF/BDF/GDF/BCI2000 reading): its pkg-config Cflags are not usable, link it directly.
find_library(BIOSIG_LIBRARY biosig REQUIRED)
find_path(BIOSIG_INCLUDE_DIR biosig.h REQUIRED)
target_link_libraries(sabci_core
  PUBLIC Eigen3::Eigen Threads::Threads ${OpenCV_LIBS}
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::URDFDOM ${BIOSIG_LIBRARY})
target_include_directories(sabci_core SYSTEM PRIVATE ${BIOSIG_INCLUDE_DIR})
target_include_directories(sabci_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(sabci_core PRIVATE
  SABCI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SABCI_INSTALL_DATADIR="${SABCI_INSTALL_DATADIR}"
  SABCI_VERSION="${PROJECT_VERSION}")
set_target_properties(sabci_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
sabci_warnings(sabci_core)
# sqrt without an errno check (core never reads errno from <cmath>): inlined as one instruction.
target_compile_options(sabci_core PRIVATE -fno-math-errno)

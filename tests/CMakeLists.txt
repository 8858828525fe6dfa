find_package(GTest REQUIRED)
# The real recordings shared with the project (../shared/data/eeg, see its README): next to
# the checkout, or the workplace's /work/shared, unless given.
if(NOT SABCI_SHARED_EEG_DIR)
  foreach(candidate "${PROJECT_SOURCE_DIR}/../shared/data/eeg" "/work/shared/data/eeg")
    if(EXISTS "${candidate}/SHA256SUMS")
      get_filename_component(SABCI_SHARED_EEG_DIR "${candidate}" ABSOLUTE)
      break()
    endif()
  endforeach()
endif()
if(NOT SABCI_SHARED_EEG_DIR)
  message(WARNING "The shared EEG recordings were not found; the tests that read them will fail. "
                  "Set -DSABCI_SHARED_EEG_DIR=/path/to/shared/data/eeg")
  set(SABCI_SHARED_EEG_DIR "${PROJECT_SOURCE_DIR}/../shared/data/eeg")
endif()
set(SABCI_SHARED_EEG_DIR "${SABCI_SHARED_EEG_DIR}" CACHE PATH "Shared real EEG recordings" FORCE)
include(GoogleTest)

# Core tests: one binary over tests/<module>/ (mirrors core/src/<module>/).
file(GLOB_RECURSE SABCI_CORE_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/time/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/rig/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cga/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/kinematics/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/robot/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/eeg/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/dsp/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/vision/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/decode/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/protocol/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/session/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/control/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lsl/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/linalg/*.cpp)
list(FILTER SABCI_CORE_TEST_SOURCES EXCLUDE REGEX "/fuzz/make_seeds\\.cpp$")
add_executable(sabci_core_tests ${SABCI_CORE_TEST_SOURCES})
find_library(EDFLIB_LIBRARY edf REQUIRED)  # EDFlib: an independent BDF+/EDF+ writer for round trips
find_package(libxdf REQUIRED)  # libxdf: an independent XDF reader (libxdf-dev)
target_link_libraries(sabci_core_tests PRIVATE sabci::core GTest::gtest_main GTest::gmock yaml-cpp
                      nlohmann_json::nlohmann_json ${EDFLIB_LIBRARY} XDF::xdf_shared)
target_include_directories(sabci_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sabci_core_tests PRIVATE SABCI_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                          SABCI_SHARED_EEG="${SABCI_SHARED_EEG_DIR}")
gtest_discover_tests(sabci_core_tests DISCOVERY_TIMEOUT 60)
# the AVX2 kernel shares no symbol with the baseline program (core/src/linalg/avx2)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
if(TARGET sabci_linalg_avx2)
  add_test(NAME Linalg.TheAvx2KernelSharesNoSymbolWithTheProgram
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/linalg/check_isolated_kernel.py
                   "$<TARGET_OBJECTS:sabci_linalg_avx2>")
  set_tests_properties(Linalg.TheAvx2KernelSharesNoSymbolWithTheProgram PROPERTIES COMMAND_EXPAND_LISTS ON)
endif()

# CLI tests: run the real sabci-cli binary and check exit statuses and JSON (CLI.md).
file(GLOB SABCI_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(sabci_cli_tests ${SABCI_CLI_TEST_SOURCES})
target_link_libraries(sabci_cli_tests PRIVATE sabci::core GTest::gtest_main nlohmann_json::nlohmann_json ${OpenCV_LIBS}
                      ${EDFLIB_LIBRARY} XDF::xdf_shared)
target_include_directories(sabci_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# npm's bids-validator 1.15, installed by scripts/setup-deps into .tools/ (issue 20)
find_program(SABCI_BIDS_VALIDATOR bids-validator PATHS ${PROJECT_SOURCE_DIR}/.tools/bids-validator/node_modules/.bin
             NO_DEFAULT_PATH)
# Debian's chromium renders the HTML report (issue 29); scripts/setup-deps installs it
find_program(SABCI_CHROMIUM chromium REQUIRED)
target_compile_definitions(sabci_cli_tests PRIVATE SABCI_CLI="$<TARGET_FILE:sabci-cli>"
                                                   SABCI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   SABCI_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                                                   SABCI_SHARED_EEG="${SABCI_SHARED_EEG_DIR}"
                                                   SABCI_BIDS_VALIDATOR="${SABCI_BIDS_VALIDATOR}"
                                                   SABCI_CHROMIUM="${SABCI_CHROMIUM}")
add_dependencies(sabci_cli_tests sabci-cli)
gtest_discover_tests(sabci_cli_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-WholeStudy.*:FatigueStudy.*")
# Each simulated study is recorded once (SetUpTestSuite) and checked by several tests: one process each.
add_test(NAME WholeStudy COMMAND sabci_cli_tests --gtest_filter=WholeStudy.*)
add_test(NAME FatigueStudy COMMAND sabci_cli_tests --gtest_filter=FatigueStudy.*)
# the longest tests first, so that a fresh tree's first ctest (no timings yet) packs the cores
set_tests_properties(WholeStudy FatigueStudy PROPERTIES COST 1000)

# The arm's URDF as other tools read it (issue 30): well-formed XML for a parser other than
# urdfdom's TinyXML (Python's expat, as ROS tools, PyBullet and MuJoCo's importer), and urdfdom's own
# check_urdf (liburdfdom-tools) finds the chain to the tool point.
find_program(SABCI_CHECK_URDF check_urdf REQUIRED)
find_program(SABCI_PYTHON3 python3 REQUIRED)
add_test(NAME Urdf.IsWellFormedXmlForAnotherParser
         COMMAND ${SABCI_PYTHON3} -c "import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot(); assert r.tag == 'robot', r.tag; print(len(r.findall('joint')), 'joints')"
                 ${PROJECT_SOURCE_DIR}/resources/robot/ax18a_arm.urdf)
add_test(NAME Urdf.CheckUrdfParsesTheChainToTheToolPoint
         COMMAND ${SABCI_CHECK_URDF} ${PROJECT_SOURCE_DIR}/resources/robot/ax18a_arm.urdf)
set_tests_properties(Urdf.CheckUrdfParsesTheChainToTheToolPoint PROPERTIES
                     PASS_REGULAR_EXPRESSION "Successfully Parsed XML.*wrist[^\n]*\n[^\n]*gripper_finger[^\n]*\n[^\n]*tool_point")

if(SABCI_BUILD_GUI)
  add_subdirectory(ui)
endif()
# Writes the seed corpora of tests/fuzz/corpus from the project's own files and formats
# (run by hand when a format changes: build/<preset>/tests/fuzz_make_seeds tests/fuzz/corpus).
add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL fuzz/make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE sabci::core ${OpenCV_LIBS})
target_compile_definitions(fuzz_make_seeds PRIVATE SABCI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SABCI_SHARED_EEG="${SABCI_SHARED_EEG_DIR}")

# Issue 33: a dataset evaluated as a Slurm job array on a real single-node Slurm (Debian's
# slurmctld, slurmd, munge; started by the script on loopback, stopped after) gives the table of
# `evaluate --jobs`.
add_test(NAME Slurm.AJobArrayGivesTheTableOfJobs COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-evaluate --participants 3)
set_tests_properties(Slurm.AJobArrayGivesTheTableOfJobs PROPERTIES ENVIRONMENT "SABCI_CLI=$<TARGET_FILE:sabci-cli>"
                     PASS_REGULAR_EXPRESSION "the same table: yes" RUN_SERIAL TRUE)

# The CLI is headless: it must not link any Qt library, whatever the build.
add_test(NAME Cli.DoesNotLinkQt COMMAND sh -c "ldd '$<TARGET_FILE:sabci-cli>' | grep -i -q 'libqt' && exit 1 || exit 0")

# scripts/setup-deps names every package this build loaded a CMake config from or compiled
# against (issue 16: Qt6Charts needs Qt6OpenGL's config, from a package nobody installed).
add_test(NAME Deps.FromSetupDeps COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-deps ${CMAKE_BINARY_DIR})

# The layers are the build's (issue 28, item 6): an include across modules that is not declared
# in core/CMakeLists.txt does not compile; every declared one does.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME Layering.AnUndeclaredIncludeAcrossModulesFailsToBuild
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.py ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
endif()

# libsabci_core: everything that computes, no Qt. One static library per module (core/src/<module>,
# its headers core/include/sabci/<module>), each declaring the modules it uses: the layers of
# docs/architecture.md, enforced by the build. A module's sources see only its own headers and
# those of the modules it declares (and theirs, as CMake passes PUBLIC dependencies on): each
# module's include directory is a folder of its own, generated here, holding one link,
# sabci/<module> -> core/include/sabci/<module>. An include across a boundary that is not
# declared does not compile (tests/layering checks that it does not).
#
# sabci_core (sabci::core) is all of them, for the console, the CLI, the tests and benchmarks.

find_library(BIOSIG_LIBRARY biosig REQUIRED)  # EDF/BDF/GDF/BCI2000 reading: its pkg-config Cflags are not usable
find_path(BIOSIG_INCLUDE_DIR biosig.h REQUIRED)

set(SABCI_MODULE_INCLUDE_ROOT ${CMAKE_CURRENT_BINARY_DIR}/modules)
set(SABCI_CORE_MODULES "" CACHE INTERNAL "")

# common's headers that other core modules share (yaml_file, parse_number, fixed_number): not
# public, but visible to the core modules that declare them (`INTERNAL common`).
file(MAKE_DIRECTORY ${SABCI_MODULE_INCLUDE_ROOT}/common-internal)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/src/common ${SABCI_MODULE_INCLUDE_ROOT}/common-internal/common SYMBOLIC)
add_library(sabci_common_internal INTERFACE)
target_include_directories(sabci_common_internal INTERFACE ${SABCI_MODULE_INCLUDE_ROOT}/common-internal)

# sabci_module(NAME [USES module...] [INTERNAL]): core/src/NAME/*.cpp as sabci_NAME
function(sabci_module name)
  cmake_parse_arguments(M "INTERNAL" "" "USES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  set(dir ${SABCI_MODULE_INCLUDE_ROOT}/${name})
  file(MAKE_DIRECTORY ${dir}/sabci)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/sabci/${name} ${dir}/sabci/${name} SYMBOLIC)
  if(NOT sources)  # headers only (cga)
    add_library(sabci_${name} INTERFACE)
    target_include_directories(sabci_${name} INTERFACE $<BUILD_INTERFACE:${dir}>)
    target_link_libraries(sabci_${name} INTERFACE Eigen3::Eigen)
    foreach(use IN LISTS M_USES)
      target_link_libraries(sabci_${name} INTERFACE sabci_${use})
    endforeach()
    set(SABCI_CORE_MODULES ${SABCI_CORE_MODULES} ${name} CACHE INTERNAL "")
    string(REPLACE ";" "," uses_csv "${M_USES}")
    set_property(GLOBAL APPEND PROPERTY SABCI_MODULE_USES "${name}:${uses_csv}")
    return()
  endif()
  add_library(sabci_${name} STATIC ${sources})
  target_include_directories(sabci_${name} PUBLIC $<BUILD_INTERFACE:${dir}>)
  foreach(use IN LISTS M_USES)
    target_link_libraries(sabci_${name} PUBLIC sabci_${use})
  endforeach()
  if(M_INTERNAL)
    target_link_libraries(sabci_${name} PRIVATE sabci_common_internal)
  endif()
  # the outside libraries: every module may use them (the layering is about sabci's own modules)
  target_link_libraries(sabci_${name}
    PUBLIC Eigen3::Eigen Threads::Threads ${OpenCV_LIBS}
    PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::URDFDOM ${BIOSIG_LIBRARY})
  target_include_directories(sabci_${name} SYSTEM PRIVATE ${BIOSIG_INCLUDE_DIR})
  target_include_directories(sabci_${name} SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(sabci_${name} PRIVATE
    SABCI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SABCI_INSTALL_DATADIR="${SABCI_INSTALL_DATADIR}"
    SABCI_VERSION="${PROJECT_VERSION}")
  set_target_properties(sabci_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  sabci_warnings(sabci_${name})
  # sqrt without an errno check (core never reads errno from <cmath>): inlined as one instruction.
  target_compile_options(sabci_${name} PRIVATE -fno-math-errno)
  set(SABCI_CORE_MODULES ${SABCI_CORE_MODULES} ${name} CACHE INTERNAL "")
  string(REPLACE ";" "," uses_csv "${M_USES}")
  set_property(GLOBAL APPEND PROPERTY SABCI_MODULE_USES "${name}:${uses_csv}")
endfunction()

# Lower to higher (docs/architecture.md, "Modules and layers").
sabci_module(common)
target_link_libraries(sabci_common PRIVATE sabci_common_internal)
sabci_module(time)
sabci_module(cga)
sabci_module(linalg)
# linalg's AVX2 + FMA kernel (core/src/linalg/avx2): only this file is compiled for AVX2, and it
# runs only where the processor has it (spd.cpp chooses at start-up); elsewhere, the baseline.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_library(sabci_linalg_avx2 OBJECT src/linalg/avx2/spd_avx2.cpp)
  target_link_libraries(sabci_linalg_avx2 PRIVATE Eigen3::Eigen)
  target_compile_options(sabci_linalg_avx2 PRIVATE -mavx2 -mfma -fno-math-errno)
  set_target_properties(sabci_linalg_avx2 PROPERTIES POSITION_INDEPENDENT_CODE ON)
  sabci_warnings(sabci_linalg_avx2)
  target_sources(sabci_linalg PRIVATE $<TARGET_OBJECTS:sabci_linalg_avx2>)
  target_compile_definitions(sabci_linalg PRIVATE SABCI_HAVE_AVX2_KERNEL)
endif()
sabci_module(rig        USES common INTERNAL)
sabci_module(lsl        USES common INTERNAL)
sabci_module(eeg        USES common time lsl INTERNAL)
sabci_module(kinematics USES common cga rig INTERNAL)
sabci_module(vision     USES common rig)
sabci_module(robot      USES common time rig kinematics)
sabci_module(dsp        USES eeg)
sabci_module(decode     USES common linalg dsp eeg)
sabci_module(protocol   USES common time eeg decode INTERNAL)
sabci_module(session    USES common eeg lsl protocol robot vision INTERNAL)
sabci_module(control    USES common kinematics protocol robot vision)
sabci_module(sim        USES common time rig eeg kinematics protocol robot vision control)
sabci_module(analysis   USES common rig eeg dsp decode protocol session INTERNAL)
sabci_module(station    USES eeg kinematics rig robot sim vision)
sabci_module(study      USES common time rig eeg kinematics vision robot decode protocol session control sim analysis station)

# Every source file of core/src belongs to a module above.
file(GLOB_RECURSE all_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
foreach(f IN LISTS all_sources)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR}/src ${f})
  string(REGEX REPLACE "/.*" "" module "${rel}")
  if(NOT module IN_LIST SABCI_CORE_MODULES)
    message(FATAL_ERROR "core/src/${rel}: module '${module}' is not declared in core/CMakeLists.txt")
  endif()
endforeach()

add_library(sabci_core INTERFACE)
add_library(sabci::core ALIAS sabci_core)
foreach(m IN LISTS SABCI_CORE_MODULES)
  target_link_libraries(sabci_core INTERFACE sabci_${m})
endforeach()

# What each module uses, for tests/layering (the probes that an undeclared include fails).
get_property(pairs GLOBAL PROPERTY SABCI_MODULE_USES)
string(REPLACE ";" "\n" lines "${pairs}")
file(WRITE ${CMAKE_BINARY_DIR}/sabci_modules.txt "${lines}\n")

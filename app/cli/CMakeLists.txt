file(GLOB SABCI_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sabci-cli ${SABCI_CLI_SOURCES})
find_package(CLI11 REQUIRED)  # Debian's libcli11-dev: the argument parsing
target_link_libraries(sabci-cli PRIVATE sabci::core nlohmann_json::nlohmann_json CLI11::CLI11)
sabci_warnings(sabci-cli)
install(TARGETS sabci-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

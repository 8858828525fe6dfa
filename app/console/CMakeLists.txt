add_executable(sabci main.cpp)
target_link_libraries(sabci PRIVATE sabci::ui)
sabci_warnings(sabci)
install(TARGETS sabci RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# GUI tests: offscreen, test-mode settings, their own main (ui_test_main.cpp).
file(GLOB SABCI_UI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sabci_ui_tests ${SABCI_UI_TEST_SOURCES})
target_link_libraries(sabci_ui_tests PRIVATE sabci::ui Qt6::Test GTest::gtest)
target_include_directories(sabci_ui_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(sabci_ui_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# The layout at a laptop's and a desktop's screen (issue 29): its own executable, one screen each.
add_executable(sabci_ui_layout_tests ${CMAKE_CURRENT_SOURCE_DIR}/layout/layout_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ui_test_main.cpp)
target_link_libraries(sabci_ui_layout_tests PRIVATE sabci::ui Qt6::Test GTest::gtest)
target_include_directories(sabci_ui_layout_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
foreach(screen 1366x768 1920x1080)
  add_test(NAME Layout.TheStopAndTheRunControlsAreOnScreenAndUncoveredDuringARun.${screen}
           COMMAND sabci_ui_layout_tests)
  set_tests_properties(Layout.TheStopAndTheRunControlsAreOnScreenAndUncoveredDuringARun.${screen}
                       PROPERTIES ENVIRONMENT "SABCI_TEST_SCREEN=${screen}")
endforeach()

# The console itself: --quit-after and --screenshot write both windows.
add_test(NAME Console.QuitsAfterAndWritesBothScreenshots
         COMMAND ${CMAKE_COMMAND} -DSABCI=$<TARGET_FILE:sabci> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/shot.png
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/console_screenshot.cmake)
set_tests_properties(Console.QuitsAfterAndWritesBothScreenshots PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# The console's options: one it cannot honour is refused with its reason (issue 29).
add_test(NAME Console.RefusesAProtocolSpeedOrModelItCannotUse
         COMMAND ${CMAKE_COMMAND} -DSABCI=$<TARGET_FILE:sabci> -P ${CMAKE_CURRENT_SOURCE_DIR}/console_options.cmake)
set_tests_properties(Console.RefusesAProtocolSpeedOrModelItCannotUse PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

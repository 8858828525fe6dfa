# libsabci_ui: Qt Widgets / Charts / Multimedia views over sabci_core. Nothing here computes
# what core already does.
file(GLOB SABCI_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
                                             ${CMAKE_CURRENT_SOURCE_DIR}/include/sabci/ui/*.hpp)
add_library(sabci_ui STATIC ${SABCI_UI_SOURCES} ${PROJECT_SOURCE_DIR}/resources/sabci.qrc)
add_library(sabci::ui ALIAS sabci_ui)
target_include_directories(sabci_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sabci_ui PUBLIC sabci::core Qt6::Widgets Qt6::Charts Qt6::Multimedia Qt6::Svg)
sabci_warnings(sabci_ui)

# The interactive 3D pages of a result and of a workspace map (docs/viewer.md, docs/workspace.md).
# Their template, style and scripts are compiled in: read here at configure time (a change
# re-runs CMake) into raw string literals, page.js as ARCIK_PAGE_JS.
foreach(_asset page.html page.css view_common.js page.js scene_panel.html map_panel.html map_page.css map_page.js)
  set(_file ${CMAKE_CURRENT_SOURCE_DIR}/${_asset})
  file(READ ${_file} _text)
  if(_text MATCHES "\\)arcik_asset\"")
    message(FATAL_ERROR "${_file} contains the raw-string delimiter )arcik_asset\"")
  endif()
  string(MAKE_C_IDENTIFIER ${_asset} _name)
  string(TOUPPER ${_name} _name)
  set(ARCIK_${_name} "${_text}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_file})
endforeach()
configure_file(page_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp @ONLY)

add_library(arcik_viewer STATIC scene_page.cpp map_page.cpp ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
target_link_libraries(arcik_viewer PUBLIC arcik_app_support arcik_scene_report)
target_include_directories(arcik_viewer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_compile_options(arcik_viewer PRIVATE -Wall -Wextra -Wpedantic)

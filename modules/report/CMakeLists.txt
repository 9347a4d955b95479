# report: a self-contained HTML page of a planning result (three.js inlined)
# and its PNG by headless Chromium. Depends on core and nlohmann_json only, so
# every executable can link it cheaply.
#
# three.js r111 and its OrbitControls come from Debian's libjs-three and are
# compiled into the library (with the page's own HTML, CSS and JS), so a
# page needs no file at run time.
find_file(ROPECAGE_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
find_file(ROPECAGE_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH)
if(NOT ROPECAGE_THREE_JS OR NOT ROPECAGE_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found in /usr/share/javascript/three: install the Debian package libjs-three "
                      "(scripts/install-deps.sh), or set ROPECAGE_THREE_JS and ROPECAGE_ORBIT_CONTROLS_JS")
endif()

set(_assets ${CMAKE_CURRENT_SOURCE_DIR}/assets)
set(_embed ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake)
# Two generated sources: the viewer (edited often) and three.js (never), so a
# viewer edit recompiles a small file only.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/assets_viewer.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/assets_viewer.cpp -DNAMESPACE=ropecage::report::assets
          "-DFILES=kViewerHtml=${_assets}/viewer.html\;kViewerCss=${_assets}/viewer.css\;kViewerJs=${_assets}/viewer.js"
          -P ${_embed}
  DEPENDS ${_assets}/viewer.html ${_assets}/viewer.css ${_assets}/viewer.js ${_embed}
  COMMENT "Embedding the report viewer (HTML, CSS, JS)")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/assets_three.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/assets_three.cpp -DNAMESPACE=ropecage::report::assets
          "-DFILES=kThreeJs=${ROPECAGE_THREE_JS}\;kOrbitControlsJs=${ROPECAGE_ORBIT_CONTROLS_JS}"
          -P ${_embed}
  DEPENDS ${ROPECAGE_THREE_JS} ${ROPECAGE_ORBIT_CONTROLS_JS} ${_embed}
  COMMENT "Embedding three.js (libjs-three)")

ropecage_module(report
  SOURCES src/decimate.cpp src/page.cpp src/browser.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/assets_viewer.cpp ${CMAKE_CURRENT_BINARY_DIR}/assets_three.cpp
  DEPS ropecage::core nlohmann_json::nlohmann_json
  TESTS test/test_decimate.cpp test/test_page.cpp test/test_browser.cpp)

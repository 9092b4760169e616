# write_view on synthetic run directories (GoogleTest).
rotorftc_test(NAME viewer_test SOURCES viewer_test.cpp DEPS rotorftc::viewer LABELS viewer)
add_dependencies(viewer_test rotorftc)

# The page in headless Chromium: web/test/browser_test.mjs makes synthetic 4- and 6-rotor run
# directories, writes their pages with the built `rotorftc view` and checks them in the browser.
# It exits 77 (skipped) only when there is no Chromium; scripts/setup.sh installs it.
add_test(NAME viewer_browser
  COMMAND ${ROTORFTC_NODE} ${PROJECT_SOURCE_DIR}/web/test/browser_test.mjs
          --rotorftc $<TARGET_FILE:rotorftc>
          --work ${CMAKE_CURRENT_BINARY_DIR}/browser
          --screenshots ${CMAKE_CURRENT_BINARY_DIR}/browser/screenshots)
set_tests_properties(viewer_browser PROPERTIES LABELS "browser" TIMEOUT 300 SKIP_RETURN_CODE 77)

# The browser replay page. web/ is bundled by esbuild (Node.js) into one HTML template, which is
# compiled in as a generated source; scripts/setup.sh installs Node.js and runs `npm ci` in web/.
set(web_dir ${PROJECT_SOURCE_DIR}/web)
find_program(ROTORFTC_NODE NAMES node nodejs)
if(NOT ROTORFTC_NODE OR NOT EXISTS ${web_dir}/node_modules/esbuild/package.json
   OR NOT EXISTS ${web_dir}/node_modules/three/package.json)
  message(FATAL_ERROR
    "rotorftc_viewer: the viewer page (web/) is built with Node.js and the npm packages of "
    "web/package-lock.json, and they are missing (node: '${ROTORFTC_NODE}', "
    "web/node_modules/esbuild, web/node_modules/three). Run `bash scripts/setup.sh` (installs "
    "nodejs, npm and chromium from Debian and runs `npm ci` in web/), then configure again.")
endif()
file(GLOB web_sources CONFIGURE_DEPENDS ${web_dir}/src/*)
set(template_cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_template.cpp)
set(template_html ${CMAKE_CURRENT_BINARY_DIR}/viewer_template.html)
add_custom_command(OUTPUT ${template_cpp} ${template_html}
  COMMAND ${ROTORFTC_NODE} ${web_dir}/build.mjs --out ${template_html} --cpp ${template_cpp}
  DEPENDS ${web_sources} ${web_dir}/build.mjs ${web_dir}/package-lock.json
  WORKING_DIRECTORY ${web_dir}
  COMMENT "Bundling the viewer page (web/) with esbuild"
  VERBATIM)
rotorftc_module(NAME viewer SOURCES viewer.cpp ${template_cpp}
  DEPS rotorftc::io rotorftc::math yaml-cpp nlohmann_json::nlohmann_json)

# The page of `prps report`: report/src/*.js bundled with three.js and uPlot by esbuild (all from
# node_modules, installed by `npm ci` in `make deps`), then embedded with the template and the
# style sheets into a generated source of the prps binary, so an installed prps needs no files
# beside it and the report needs no network (docs/dependencies.md).
find_program(PRPS_NODE node)
set(PRPS_REPORT_MODULES ${CMAKE_CURRENT_SOURCE_DIR}/node_modules)
if(NOT PRPS_NODE OR NOT EXISTS ${PRPS_REPORT_MODULES}/.package-lock.json)
  message(FATAL_ERROR "prps report needs Node.js and report/node_modules: run `make deps` "
                      "(it runs `npm ci` in report/), or `cd report && npm ci`")
endif()

file(GLOB PRPS_REPORT_JS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
set(PRPS_REPORT_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/report.js)
add_custom_command(
  OUTPUT ${PRPS_REPORT_BUNDLE}
  COMMAND ${PRPS_REPORT_MODULES}/.bin/esbuild src/main.js --bundle --minify
          --format=iife --target=es2020 --legal-comments=eof --log-level=warning
          --outfile=${PRPS_REPORT_BUNDLE}
  DEPENDS ${PRPS_REPORT_JS} ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  VERBATIM
  COMMENT "Bundling the report page (esbuild)")

set(PRPS_REPORT_CSS ${PRPS_REPORT_MODULES}/uplot/dist/uPlot.min.css
                    ${CMAKE_CURRENT_SOURCE_DIR}/src/style.css)
set(PRPS_REPORT_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
add_custom_command(
  OUTPUT ${PRPS_REPORT_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DHTML=${CMAKE_CURRENT_SOURCE_DIR}/src/report.html
          "-DCSS=${PRPS_REPORT_CSS}" -DJS=${PRPS_REPORT_BUNDLE} -DOUT=${PRPS_REPORT_ASSETS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  VERBATIM
  DEPENDS ${PRPS_REPORT_BUNDLE} ${PRPS_REPORT_CSS} ${CMAKE_CURRENT_SOURCE_DIR}/src/report.html
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the report page into prps")
# The rule lives in this folder, the target one up: a custom target orders the two.
add_custom_target(prps_report_assets DEPENDS ${PRPS_REPORT_ASSETS})
target_sources(prps PRIVATE ${PRPS_REPORT_ASSETS})
add_dependencies(prps prps_report_assets)
# Literals of hundreds of kilobytes are the point of this file (clang's -Wpedantic warns above
# 64 KiB). The property is set where the target lives (source properties are per directory).
set_source_files_properties(${PRPS_REPORT_ASSETS} TARGET_DIRECTORY prps
                            PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
if(TARGET prps_dispatch)
  target_sources(prps_dispatch PRIVATE ${PRPS_REPORT_ASSETS})
  add_dependencies(prps_dispatch prps_report_assets)
endif()

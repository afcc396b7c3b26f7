# libFuzzer targets (make fuzz): clang only, configured on its own in build-fuzz with
# PRPS_SANITIZE=ON, so the library they link is instrumented for coverage and sanitizers too.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PRPS_BUILD_FUZZ needs clang (CXX=clang++)")
endif()

target_compile_options(prps_lib PRIVATE -fsanitize=fuzzer-no-link)

add_executable(fuzz_scenario fuzz_scenario.cpp)
# At the top of build-fuzz, where make fuzz-ci and fuzz-long run it.
set_target_properties(fuzz_scenario PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_scenario PRIVATE prps_lib prps_warnings)

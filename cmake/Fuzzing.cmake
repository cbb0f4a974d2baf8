# PATCHLIGHT_BUILD_FUZZERS: instrument everything built after this for libFuzzer's coverage
# (-fsanitize=fuzzer-no-link) and for ASan/UBSan, so a reader bug deep in a library is found.
# The fuzz targets themselves link -fsanitize=fuzzer (fuzz/CMakeLists.txt); the unit tests and
# the program of the same build (preset "sanitize") link only the sanitizer runtimes, whose
# default coverage callbacks do nothing, so one instrumented build serves the sanitizer run and
# the fuzzers. Line tables only (-gline-tables-only): the sanitizers' stack traces name file
# and line, at a fraction of full debug information's compile time. Clang only: GCC has no
# libFuzzer. On Debian the runtime is in libclang-rt-14-dev.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PATCHLIGHT_BUILD_FUZZERS needs clang (libFuzzer), got "
                      "${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -gline-tables-only)
add_link_options(-fsanitize=address,undefined)

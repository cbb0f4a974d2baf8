# PATCHLIGHT_BUILD_FUZZERS: instrument everything built after this for libFuzzer's coverage
# (-fsanitize=fuzzer-no-link) and for ASan/UBSan, so a reader bug deep in a library is found.
# The fuzz targets themselves link -fsanitize=fuzzer (fuzz/CMakeLists.txt). Clang only: GCC
# has no libFuzzer. On Debian the runtime is in libclang-rt-14-dev.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PATCHLIGHT_BUILD_FUZZERS needs clang (libFuzzer), got "
                      "${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=address,undefined)

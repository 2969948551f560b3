# libFuzzer target for the reader and the model builder (configure with clang and
# -DCHOP_FUZZ=ON). The stages it covers are compiled again here with coverage
# instrumentation; the rest of the library is not needed.
set(CHOP_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
add_executable(chop_fuzz_reader
  fuzz_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/diag/diagnostic.cpp
  ${PROJECT_SOURCE_DIR}/src/sexpr/reader.cpp
  ${PROJECT_SOURCE_DIR}/src/lang/terms.cpp
  ${PROJECT_SOURCE_DIR}/src/lang/builder.cpp
  ${PROJECT_SOURCE_DIR}/src/lang/hddl_builder.cpp
  ${PROJECT_SOURCE_DIR}/src/lang/printer.cpp
  ${PROJECT_SOURCE_DIR}/src/lang/checks.cpp
  ${PROJECT_SOURCE_DIR}/src/lang/loader.cpp)
target_include_directories(chop_fuzz_reader PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
target_compile_options(chop_fuzz_reader PRIVATE ${CHOP_FUZZ_FLAGS} -g)
target_link_options(chop_fuzz_reader PRIVATE ${CHOP_FUZZ_FLAGS})

# libFuzzer target for the request decoding of `chop serve` (src/serve/service.cpp and
# what it calls), over the whole library built by this configuration.
add_executable(chop_fuzz_serve
  fuzz_serve.cpp
  ${PROJECT_SOURCE_DIR}/src/serve/positioned.cpp
  ${PROJECT_SOURCE_DIR}/src/serve/credentials.cpp
  ${PROJECT_SOURCE_DIR}/src/serve/access.cpp
  ${PROJECT_SOURCE_DIR}/src/serve/journal.cpp
  ${PROJECT_SOURCE_DIR}/src/serve/service.cpp
  ${PROJECT_SOURCE_DIR}/src/serve/page.cpp)
target_include_directories(chop_fuzz_serve PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(chop_fuzz_serve PRIVATE CHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(chop_fuzz_serve PRIVATE ${CHOP_FUZZ_FLAGS} -g)
target_link_options(chop_fuzz_serve PRIVATE ${CHOP_FUZZ_FLAGS})
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
target_link_libraries(chop_fuzz_serve PRIVATE chop::chop OpenSSL::Crypto)

# chop_serve: the HTTP server of `chop serve`, on the public API (include/chop/) alone.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
# libcrypto for the credentials' SHA-256, libssl for HTTPS (Debian's libssl-dev). Only
# here: the planner (chop::chop) links neither.
find_package(OpenSSL 3 REQUIRED COMPONENTS SSL Crypto)
add_library(chop_serve STATIC
  positioned.cpp
  credentials.cpp
  access.cpp
  tls.cpp
  journal.cpp
  service.cpp
  page.cpp
  server.cpp)
add_library(chop::serve ALIAS chop_serve)
target_include_directories(chop_serve PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(chop_serve PUBLIC chop::chop PRIVATE PkgConfig::CPP_HTTPLIB OpenSSL::SSL OpenSSL::Crypto Threads::Threads chop_warnings)
# httplib listens with a backlog of 5: 100 /events clients and 16 callers connecting at
# once overflowed it, and a dropped connection waits a second for its SYN to be resent.
target_compile_definitions(chop_serve PRIVATE CPPHTTPLIB_LISTEN_BACKLOG=256)

# The server of `chop serve`, on the public API (include/chop/) alone, in two libraries:
# chop_journal, the journal's reader and writer, which `chop run --journal` also uses and
# which loads no HTTP or TLS library; and chop_serve, the HTTP server (cpp-httplib, which
# loads TLS and compression libraries; OpenSSL for the credentials and HTTPS), linked only
# into the server program chop-serve.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
add_library(chop_journal STATIC
  positioned.cpp
  journal.cpp)
add_library(chop::journal ALIAS chop_journal)
target_include_directories(chop_journal PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(chop_journal PUBLIC chop::chop Threads::Threads PRIVATE chop_warnings)

# libcrypto for the credentials' SHA-256, libssl for HTTPS (Debian's libssl-dev). Only
# here: the planner (chop::chop) links neither.
find_package(OpenSSL 3 REQUIRED COMPONENTS SSL Crypto)
add_library(chop_serve STATIC
  credentials.cpp
  access.cpp
  tls.cpp
  views.cpp
  service.cpp
  page.cpp
  server.cpp)
add_library(chop::serve ALIAS chop_serve)
target_link_libraries(chop_serve PUBLIC chop::journal PRIVATE PkgConfig::CPP_HTTPLIB OpenSSL::SSL OpenSSL::Crypto Threads::Threads chop_warnings)
# httplib listens with a backlog of 5: 100 /events clients and 16 callers connecting at
# once overflowed it, and a dropped connection waits a second for its SYN to be resent.
target_compile_definitions(chop_serve PRIVATE CPPHTTPLIB_LISTEN_BACKLOG=256)

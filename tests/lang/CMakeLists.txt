chop_add_test(lang_reject_test test_reject.cpp)
chop_add_test(lang_roundtrip_test test_roundtrip.cpp)
# The reject corpora through every path that reads a domain (the binary's subcommands, Session, Executive, Simulation).
chop_add_test(lang_reject_paths_test reject_paths_test.cpp)
if(CHOP_SANITIZE)
  target_compile_definitions(lang_reject_paths_test PRIVATE CHOP_SANITIZED_BUILD)
endif()

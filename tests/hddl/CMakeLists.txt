# Tests of the HDDL reader: the reject corpus, HDDL versions of JSHOP2 examples that
# plan to the same plans, partial orders and goals with hand-counted plan sets, and
# every plan checked in the competition's format by the decomposition checker.
chop_add_test(hddl_test hddl_test.cpp)
add_dependencies(hddl_test chop_tool)
# The competition's rules on chop's own HDDL corpus (tests/hddl/competition): names as
# written, the validator's strict and lenient modes, where a method's precondition must
# hold, the exit codes of a search that proves nothing, and the memory limit.
chop_add_test(hddl_competition_test competition_test.cpp)
add_dependencies(hddl_competition_test chop_tool)

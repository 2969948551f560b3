# Tests of the world state: a kept state brought to new atoms (State::assign,
# ReusableState) answers as a state built afresh.
chop_add_test(state_reuse_test reuse_test.cpp)

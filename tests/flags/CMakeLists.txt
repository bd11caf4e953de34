# Tests of the option toolkit (flags/): the walker, typed values and their messages, and the
# option table's help printed from the defaults.
subfdc_add_gtest(flags_tests SOURCES test_flags.cpp LIBS subfdc_flags)

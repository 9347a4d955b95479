// A shared library that is not a ropecage plugin: no entry points at all.
extern "C" int ropecage_test_not_a_plugin() { return 42; }

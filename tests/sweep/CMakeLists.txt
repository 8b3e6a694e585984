# The sweep spec, its expansion into runs, and the tables and OMPL logs read from run folders.
softplan_add_test(sweep_tests SOURCES sweep_spec_test.cpp sweep_results_test.cpp
  LIBS softplan_sweep)

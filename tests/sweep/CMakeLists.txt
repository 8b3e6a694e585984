# The sweep spec, its expansion into runs, and the tables and OMPL logs read from run folders.
softplan_add_test(sweep_tests SOURCES sweep_spec_test.cpp sweep_results_test.cpp
  LIBS softplan_sweep)

# The worker pool of `softplan sweep`: exit codes, crashes, deadlines, concurrency, logs.
softplan_add_test(sweep_process_pool_tests SOURCES process_pool_test.cpp LIBS softplan_sweep)

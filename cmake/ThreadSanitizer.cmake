# SOFTPLAN_SANITIZE_THREAD: ThreadSanitizer, for the thread-determinism tests (preset tsan,
# scripts/test.sh builds and runs only tests/plan's thread_determinism_tests with it). OMPL, Boost
# and the other Debian libraries are not instrumented: tests/tsan.supp names what TSan cannot see
# the synchronisation of there. Not with SOFTPLAN_SANITIZE (ASan and TSan exclude each other), and
# without the Python bindings (an interpreter does not load the TSan runtime).
option(SOFTPLAN_SANITIZE_THREAD "Build with ThreadSanitizer (the thread-determinism tests)" OFF)
if(SOFTPLAN_SANITIZE_THREAD)
  if(SOFTPLAN_SANITIZE)
    message(FATAL_ERROR "SOFTPLAN_SANITIZE_THREAD and SOFTPLAN_SANITIZE cannot be combined")
  endif()
  set(SOFTPLAN_BUILD_PYTHON OFF)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Test setups for the hardening configurations (scripts/run-hardening.sh):
#   meson test --setup valgrind   memcheck over every compiled test, in any build
#   meson test --setup asan       in a build configured with -Db_sanitize=address,undefined
#   meson test --setup tsan       in a build configured with -Db_sanitize=thread
# Suites of tests that are scripts, not compiled programs, are left out: wrapping
# an interpreter checks the interpreter, not the library.
hardening_script_suites = ['abi', 'headers', 'scripts', 'consumer', 'python', 'install',
                           'tools']
# Each configuration below runs every test once, on the dispatched path: the
# per-ISA reruns ('isa-rerun') and the slowest tests' full forms ('full') are
# the normal build's (scripts/run-tests.sh, .ci/run).
once_suites = ['isa-rerun', 'full']

# `meson test` without --setup: everything but the full forms, which
# `meson test --suite full` runs.
add_test_setup('default', exclude_suites : ['full'], is_default : true)

# Under memcheck a program runs 30 to 50 times slower: the tracer's Monte Carlo
# tests, the stability suite, the model-against-tracer accuracy suite and the
# sampler's statistics (1e6 draws a setup; test_normal's long double, which
# memcheck computes in double) would take most of CI's time there, so they run
# under the sanitizers only.
valgrind_excluded_suites = hardening_script_suites + ['trace', 'stability', 'accuracy',
                                                      'sampling']

valgrind = find_program('valgrind', required : false)
if valgrind.found()
  add_test_setup('valgrind',
    exe_wrapper : [valgrind, '--tool=memcheck', '--error-exitcode=99', '--leak-check=full',
                   '--errors-for-leak-kinds=definite,indirect', '--show-leak-kinds=definite,indirect',
                   '--track-fds=no', '--quiet'],
    timeout_multiplier : 20,
    exclude_suites : valgrind_excluded_suites + once_suites)
endif

add_test_setup('asan',
  env : {'ASAN_OPTIONS' : 'detect_leaks=1:abort_on_error=1:halt_on_error=1:strict_string_checks=1',
         'UBSAN_OPTIONS' : 'print_stacktrace=1:halt_on_error=1'},
  timeout_multiplier : 5,
  exclude_suites : hardening_script_suites + once_suites)

add_test_setup('tsan',
  env : {'TSAN_OPTIONS' : 'halt_on_error=1:second_deadlock_stack=1'},
  timeout_multiplier : 10,
  exclude_suites : hardening_script_suites + once_suites)

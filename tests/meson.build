# The core's tests: each an executable that prints its checks and exits non-zero
# on any failure. Public-API tests link the shared library; tests of internal
# pieces link the same objects statically.

# Tests of vector code, the list in one place: those that make models and evaluate,
# sample or tabulate through the calls the kernels serve (single items run them
# too, eval.c). Each runs as NAME on the dispatched path (no MARSCHNER_ISA: the
# widest ISA this CPU runs) and again as NAME@ISA under MARSCHNER_ISA=ISA for every
# narrower one (scalar, sse2, avx2), in suites 'isa', 'isa-ISA' and 'isa-rerun';
# isa_guard.c skips a rerun, saying why, where this CPU or build lacks the ISA or
# where it is the widest (NAME ran it). The tracer-bound suites (trace, accuracy),
# tables, fit, ABI, headers and the Rust consumer evaluate no kernel of their own
# and run once; neither do elliptical models (test_furnace_ellipse,
# test_ellipse_energy: the scalar path on every ISA, simd/dispatch.c; test_gradient
# checks its elliptical fibers in its run without MARSCHNER_ISA alone) nor tests of
# internal pieces that make no model (test_power, test_normal, test_longitudinal,
# test_exit_roots), nor two whose time goes to what no ISA changes: test_power_energy
# (19 s a run, its long-double references; its single cubic items are the scalar
# path on every ISA, dispatch.c's scalar_below) and the eval-gradient corpus (25 s a
# run, elliptical models tabulating their TRT power; the S it gives is the eval
# call's, whose corpus, eval-angles, is rerun). test_simd, test_frame and
# test_table_simd compare every ISA with the scalar path inside one run,
# test_stability every ISA with the quad-precision reference, and test_vmath is
# built per ISA: suite 'isa' too.
isa_rerun_tests = [
  'test_r_lobe', 'test_energy_integral', 'test_symmetry', 'test_continuity', 'test_bad_input',
  'test_batch', 'test_check_batch', 'test_kajiya_kay', 'test_gradient', 'test_features',
  'test_plan', 'test_table', 'test_params_1_3', 'test_furnace',
  'test_struct_sizes', 'test_edges_1_4', 'test_sample', 'test_sample_chi2', 'test_sample_holes',
  'vectors-c',
  'fuzz-corpus-params', 'fuzz-corpus-eval-angles', 'fuzz-corpus-eval-dirs',
  'fuzz-corpus-check-batch', 'fuzz-corpus-plan',
  'fuzz-corpus-sample', 'fuzz-corpus-table-eval',
]
# SSE2 runs the cubic and exact models on the scalar path (dispatch.c: two lanes do
# not pay for the kernels), and its kernels serve Kajiya-Kay, the direction calls
# and tables: for these tests of the angle calls of the hair model alone, an SSE2
# rerun is the scalar one again, and is not registered.
isa_angles_only = ['test_r_lobe', 'test_energy_integral', 'test_symmetry', 'test_continuity',
                   'test_plan', 'test_params_1_3', 'test_furnace']
# Without kernels (-Dsimd=disabled, other architectures) NAME is the scalar path
# and nothing is rerun.
isa_names = []
if simd_kernels_built
  isa_names = ['scalar']
  foreach isa : simd_isas
    isa_names += isa[0]
  endforeach
endif
test_isa_args = ['-DTEST_SIMD_KERNELS=' + (simd_kernels_built ? '1' : '0')]
isa_guard = static_library('isa_guard', 'isa_guard.c', c_args : test_isa_args)
# The slowest tests' full forms (more draws, every setup or angle; their `--full`),
# run by .ci/run (`meson test --suite full`); the default test setup leaves them out
# (tests/setups/meson.build), so `meson test` runs the fast forms only.
full_form_tests = ['test_sample_chi2', 'test_sample', 'test_furnace']
public_tests = [
  'test_r_lobe',
  'test_energy_integral',
  'test_symmetry',
  'test_continuity',
  'test_bad_input',
  'test_batch',
  'test_check_batch',
  'test_version',
  'test_kajiya_kay',
  'test_gradient',
  'test_features',
  'test_plan',
  'test_table',
  'test_params_1_3',
  'test_struct_sizes',
  'test_edges_1_4',
  'test_furnace',
  'test_furnace_ellipse',
  'test_power_energy',
]

foreach t : public_tests
  # test_version compares the header with meson.build's project version.
  version_arg = '-DMARSCHNER_PROJECT_VERSION="@0@"'.format(meson.project_version())
  exe = executable(t, t + '.c', dependencies : [marschner_dep, m_dep],
    c_args : t == 'test_version' ? [version_arg] : [],
    link_whole : t in isa_rerun_tests ? [isa_guard] : [])
  # Generous: the furnace's quadrature takes 28 s alone, more beside other tests.
  test(t, exe, suite : t in isa_rerun_tests ? ['core', 'isa'] : 'core', timeout : 300,
    priority : test_priority.get(t, 0))
  if t in isa_rerun_tests
    foreach isa : isa_names
      if not (isa == 'sse2' and t in isa_angles_only)
        test(t + '@' + isa, exe, env : {'MARSCHNER_ISA' : isa}, timeout : 300,
          suite : ['isa', 'isa-' + isa, 'isa-rerun'], priority : test_priority.get(t, 0))
      endif
    endforeach
  endif
  if t in full_form_tests
    test(t + '-full', exe, args : ['--full'], suite : 'full', timeout : 900,
      priority : test_priority.get(t + '-full', test_priority.get(t, 0)))
  endif
endforeach

internal_tests = [
  'test_simd',
  'test_table_simd',
  'test_exit_roots',
  'test_frame',
  'test_longitudinal',
  'test_power',
  'test_trt_power',
]

foreach t : internal_tests
  per_isa = t in ['test_simd', 'test_table_simd', 'test_frame']
  exe = executable(t, t + '.c', dependencies : [marschner_internal_dep],
    c_args : t == 'test_simd' ? test_isa_args : [])
  test(t, exe, suite : per_isa ? ['core', 'isa'] : 'core', timeout : 120,
    priority : test_priority.get(t, 0))
endforeach

# The vector math, built with each ISA's flags as the kernels are (simd_isas and
# simd_common of libmarschner/meson.build), so that its lane loops run that ISA's
# vector code; isa_guard.c skips a build whose ISA this CPU lacks. Without kernels
# it is built once with the default flags.
if simd_kernels_built
  foreach isa : simd_isas
    exe = executable('test_vmath_' + isa[0], 'test_vmath.c',
      dependencies : [marschner_internal_dep],
      c_args : simd_common + isa[1] + ['-DTEST_VMATH_ISA="' + isa[0] + '"'],
      link_whole : isa_guard)
    test('test_vmath_' + isa[0], exe, env : {'MARSCHNER_TEST_ISA' : isa[0]},
      suite : ['core', 'isa', 'isa-' + isa[0]], timeout : 120)
  endforeach
else
  # Its lane loops are `omp simd` ones: -fopenmp-simd where the compiler has it, else
  # they are plain loops (the pragma ignored, not warned about).
  test('test_vmath', executable('test_vmath', 'test_vmath.c',
    dependencies : [marschner_internal_dep],
    c_args : cc.has_argument('-fopenmp-simd') ? ['-fopenmp-simd'] : ['-Wno-unknown-pragmas']),
    suite : 'core', timeout : 120)
endif

subdir('sampling')

# A program built against the installed header and .pc reproduces the numbers
# (where pkg-config and bash are there to build it).
if find_program('pkg-config', required : false).found() and find_program('bash', required : false).found()
  test('install_consumer', find_program('install/check-install.sh'),
    args : [meson.project_build_root(), meson.project_source_root()],
    depends : libmarschner, suite : 'install', is_parallel : false, timeout : 120,
    priority : alone_priority)
  # The README's commands for an install in a folder of one's own, as written: a
  # core-only build installed into a scratch prefix (about a minute).
  python3_for_install = find_program('python3', required : false)
  if python3_for_install.found()
    test('install_readme', python3_for_install,
      args : [files('install/readme_consumer.py'), meson.project_source_root()],
      suite : 'install', is_parallel : false, timeout : 900, priority : alone_priority)
  endif
endif

# The stability suite, against the quad-precision reference evaluation.
if have_model_quad
  # Every ISA in one run, against one quad-precision reference (its cost).
  test_stability_exe = executable('test_stability', 'test_stability.c',
    dependencies : [marschner_dep, model_quad_dep, m_dep], c_args : test_isa_args)
  test('test_stability', test_stability_exe, suite : ['stability', 'isa'], timeout : 300,
    priority : test_priority['test_stability'])
  test_ellipse_quad_exe = executable('test_ellipse_quad', 'test_ellipse_quad.c',
    dependencies : [marschner_dep, model_quad_dep, m_dep])
  test('test_ellipse_quad', test_ellipse_quad_exe, suite : 'stability', timeout : 300)
endif

# The model against the traced fiber, where the tools' tracer is built.
if is_variable('trace_dep')
  subdir('accuracy')
endif

# Proving the ABI and hardening: one folder each.
subdir('abi')
subdir('headers')
subdir('vectors')
subdir('consumer-rust')
subdir('fuzz')
subdir('threads')
subdir('setups')

# Elliptical fibers against the ray-traced fiber (the tracer's library is C++).
if is_variable('trace_dep')
  test_elliptical_exe = executable('test_elliptical', 'accuracy/elliptical.cpp',
    dependencies : [marschner_internal_dep, trace_dep],
    override_options : ['cpp_std=c++17'])
  test('test_elliptical', test_elliptical_exe, suite : 'accuracy', timeout : 180,
    is_parallel : false, priority : alone_priority)
endif

# The conserving glint and the residual lobe against the ray tracer (where the
# tools, and so the tracer library, are built).
if is_variable('trace_dep')
  test_power_trace_exe = executable('test_power_trace', 'test_power_trace.cpp',
    dependencies : [marschner_dep, trace_dep],
    override_options : ['cpp_std=c++17'])
  test('test_power_trace', test_power_trace_exe, suite : 'trace', timeout : 120)
  test_ellipse_energy_exe = executable('test_ellipse_energy', 'test_ellipse_energy.cpp',
    dependencies : [marschner_dep, trace_dep],
    override_options : ['cpp_std=c++17'])
  test('test_ellipse_energy', test_ellipse_energy_exe, suite : 'trace', timeout : 600,
    priority : test_priority['test_ellipse_energy'])
endif

# The core's tests: each an executable that prints its checks and exits non-zero
# on any failure. Public-API tests link the shared library; tests of internal
# pieces link the same objects statically.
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
    c_args : t == 'test_version' ? [version_arg] : [])
  # Generous: the furnace's quadrature takes 28 s alone, more beside other tests.
  test(t, exe, suite : 'core', timeout : 300)
endforeach

internal_tests = [
  'test_simd',
  'test_table_simd',
  'test_vmath',
  'test_exit_roots',
  'test_frame',
  'test_longitudinal',
  'test_power',
]

foreach t : internal_tests
  exe = executable(t, t + '.c', dependencies : [marschner_internal_dep])
  test(t, exe, suite : 'core', timeout : 120)
endforeach

subdir('sampling')

# A program built against the installed header and .pc reproduces the numbers
# (where pkg-config and bash are there to build it).
if find_program('pkg-config', required : false).found() and find_program('bash', required : false).found()
  test('install_consumer', find_program('install/check-install.sh'),
    args : [meson.project_build_root(), meson.project_source_root()],
    depends : libmarschner, suite : 'install', is_parallel : false, timeout : 120)
  # The README's commands for an install in a folder of one's own, as written: a
  # core-only build installed into a scratch prefix (about a minute).
  python3_for_install = find_program('python3', required : false)
  if python3_for_install.found()
    test('install_readme', python3_for_install,
      args : [files('install/readme_consumer.py'), meson.project_source_root()],
      suite : 'install', is_parallel : false, timeout : 900)
  endif
endif

# The stability suite, against the quad-precision reference evaluation.
if have_model_quad
  test_stability_exe = executable('test_stability', 'test_stability.c',
    dependencies : [marschner_dep, model_quad_dep, m_dep])
  test('test_stability', test_stability_exe, suite : 'stability', timeout : 300)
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
    is_parallel : false)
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
  test('test_ellipse_energy', test_ellipse_energy_exe, suite : 'trace', timeout : 600)
endif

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
  'test_version',
  'test_kajiya_kay',
]

foreach t : public_tests
  exe = executable(t, t + '.c', dependencies : [marschner_dep, m_dep])
  test(t, exe, suite : 'core')
endforeach

internal_tests = [
  'test_exit_roots',
]

foreach t : internal_tests
  exe = executable(t, t + '.c', dependencies : [marschner_internal_dep])
  test(t, exe, suite : 'core', timeout : 120)
endforeach

# A program built against the installed header and .pc reproduces the numbers.
test('install_consumer', find_program('install/check-install.sh'),
  args : [meson.project_build_root(), meson.project_source_root()],
  depends : libmarschner, suite : 'install', is_parallel : false)

# The stability suite, against a quad-precision reference evaluation.
quadmath_dep = cc.find_library('quadmath')
# __float128 and its Q constants are GNU C: this one target is gnu99, not pedantic.
model_quad = static_library('model_quad', 'reference/model_quad.c',
  include_directories : include_directories('../libmarschner/include'),
  override_options : ['c_std=gnu99', 'warning_level=2'],
  dependencies : [quadmath_dep, m_dep])
test_stability_exe = executable('test_stability', 'test_stability.c',
  link_with : model_quad,
  dependencies : [marschner_dep, quadmath_dep, m_dep])
test('test_stability', test_stability_exe, suite : 'stability', timeout : 300)

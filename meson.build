project('libmarschner', 'c',
  version : '1.3.0',
  license : 'MIT',
  meson_version : '>= 1.0.1',
  default_options : [
    'c_std=c99',
    'warning_level=3',
    'buildtype=debugoptimized',
    'b_ndebug=if-release',
  ])

cc = meson.get_compiler('c')
m_dep = cc.find_library('m', required : false)

# The Python package (bindings/python) as a wheel: pyproject.toml turns this on for
# `pip install .` (meson-python). The library is then installed inside the package,
# beside the extension, and the C++ tools and tests are left out.
python_package = false
if get_option('python').allowed()
  py = import('python').find_installation(pure : false, required : get_option('python'))
  python_package = py.found()
endif
lib_install_dir = python_package ? py.get_install_dir() / 'marschner' : get_option('libdir')

subdir('libmarschner')

# The order tests start in (meson test starts the higher priority first): the
# longest first, so that the two cores do not end with one long test running
# alone. Each is about the seconds the test took in CI's slowest configuration for
# it (memcheck, ASan + UBSan or the normal build, 2 cores); a rerun NAME@ISA and a
# full form NAME-full take NAME's unless listed.
test_priority = {
  'test_table' : 100, 'fit_traced-full' : 89, 'test_simd' : 79, 'test_sample_chi2-full' : 76,
  'test_symmetry' : 74, 'fit_traced' : 59, 'test_gradient' : 53, 'bake' : 50,
  'test_furnace_ellipse' : 42, 'test_ellipse_energy' : 36, 'test_batch' : 34,
  'test_stability' : 30, 'test_table_simd' : 27, 'test_power_energy' : 26, 'test_power' : 24,
  'test_energy_integral' : 23, 'test_continuity' : 22, 'test_sample' : 22, 'vectors-c' : 21,
  'test_sample_chi2' : 19, 'test_furnace' : 18, 'fit_statistics' : 18, 'fit_cli' : 17,
  'bake-cli' : 14, 'bench-cli' : 12, 'full-disk-bench' : 10, 'test_plan' : 10,
}
# A test that runs alone (is_parallel false: the tracer's two threads, the installs)
# waits for every test running before it to end; started before all others, it
# waits for none.
alone_priority = 1000

# The quad-precision reference model: a yardstick for the tests and the benchmark,
# never part of the library.
if get_option('tests') or get_option('tools').allowed()
  subdir('reference')
endif

if get_option('tools').allowed()
  subdir('tools')
  # What the tools' help names, under the prefix's share/marschner (tools/meson.build).
  install_data('README.md', install_dir : share_dir)
  install_subdir('docs', install_dir : share_dir)
  install_subdir('examples', install_dir : share_dir)
  install_subdir('data', install_dir : share_dir)
endif

if get_option('tests')
  subdir('tests')
endif

if python_package
  subdir('bindings/python')
endif

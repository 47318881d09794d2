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

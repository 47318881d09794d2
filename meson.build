project('libmarschner', 'c',
  version : '1.2.0',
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

subdir('libmarschner')

# The quad-precision reference model: a yardstick for the tests and the benchmark,
# never part of the library.
if get_option('tests') or get_option('tools').allowed()
  subdir('reference')
endif

if get_option('tools').allowed()
  subdir('tools')
endif

if get_option('tests')
  subdir('tests')
endif

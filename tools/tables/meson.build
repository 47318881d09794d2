# The table reader and writer every tool links (docs/tables.md).
# A system include: clang warns inside OpenEXR's own headers (unused parameters),
# which are not this project's to fix.
openexr_dep = dependency('OpenEXR', version : '>= 3.1', required : get_option('openexr'),
  include_type : 'system')

tables_sources = files('table.cpp', 'csv.cpp')
tables_args = ['-DMARSCHNER_TABLES_HAVE_OPENEXR=' + (openexr_dep.found() ? '1' : '0')]
if openexr_dep.found()
  tables_sources += files('exr.cpp', 'exr_scan.cpp')
endif

tables_lib = static_library('marschner_tables', tables_sources,
  cpp_args : tables_args,
  include_directories : include_directories('../common'),
  dependencies : openexr_dep,
  override_options : ['cpp_std=c++17'],
  install : false)

tables_dep = declare_dependency(
  link_with : tables_lib,
  include_directories : include_directories('.'),
  dependencies : openexr_dep)

if get_option('tests')
  test_tables_exe = executable('test-tables', 'test_tables.cpp',
    dependencies : tables_dep,
    cpp_args : tables_args,
    override_options : ['cpp_std=c++17'])
  test('tables', test_tables_exe, suite : 'tables', timeout : 60,
    workdir : meson.current_build_dir())
endif

if get_option('tests')
  test_hostile_exe = executable('test-tables-hostile', 'test_hostile.cpp',
    dependencies : tables_dep,
    cpp_args : tables_args,
    override_options : ['cpp_std=c++17'])
  test('tables_hostile', test_hostile_exe, suite : 'tables', timeout : 60,
    workdir : meson.current_build_dir())
endif

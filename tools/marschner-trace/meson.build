# The virtual gonio-photometer: exact ray tracing of one fiber (docs/tracer.md).
threads_dep = dependency('threads')

trace_lib = static_library('marschner_trace_core',
  'cross_section.cpp', 'optics.cpp', 'tracer.cpp',
  dependencies : threads_dep,
  override_options : ['cpp_std=c++17'],
  install : false)

trace_dep = declare_dependency(
  link_with : trace_lib,
  include_directories : include_directories('.'),
  dependencies : threads_dep)

marschner_trace_exe = executable('marschner-trace', 'main.cpp',
  dependencies : [trace_dep, tables_dep],
  override_options : ['cpp_std=c++17'],
  install : true)

if get_option('tests')
  test_trace_exe = executable('test-trace', 'test_trace.cpp',
    dependencies : [trace_dep, tables_dep],
    override_options : ['cpp_std=c++17'])
  foreach t : ['r-lobe', 'paths', 'energy', 'convergence', 'reciprocity', 'determinism']
    test('trace-' + t, test_trace_exe, args : [t], suite : 'trace', timeout : 240,
      workdir : meson.current_build_dir(), is_parallel : false)
  endforeach
endif

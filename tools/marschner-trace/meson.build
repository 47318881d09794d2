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
  dependencies : [trace_dep, tables_dep, output_files_dep, cli_dep, share_dir_dep],
  override_options : ['cpp_std=c++17'],
  install_rpath : tools_rpath,
  install : true)

if get_option('tests')
  test_trace_exe = executable('test-trace', 'test_trace.cpp',
    dependencies : [trace_dep, tables_dep],
    override_options : ['cpp_std=c++17'])
  foreach t : ['r-lobe', 'paths', 'energy', 'convergence', 'reciprocity', 'determinism']
    test('trace-' + t, test_trace_exe, args : [t], suite : 'trace', timeout : 240,
      workdir : meson.current_build_dir(), is_parallel : false, priority : alone_priority)
  endforeach
endif

if get_option('tests')
  # data/README.md's recipe must give the bundled table again, byte for byte.
  bundled = meson.project_source_root() / 'data' / 'brown-fiber.csv'
  test('trace-bundled-table', find_program('sh'),
    args : ['-c', '"$1" --eta 1.55 --sigma-a 0.5,0.8,1.4 --axis-ratio 0.9 --tilt -3 ' +
            '--roughness 5 --theta-i -30,0,30 --phi-i 0 --theta-bins 36 --phi-bins 36 ' +
            '--rays 40000 --seed 2003 --digits 6 --quiet bundled-table.csv && ' +
            'cmp bundled-table.csv "$2"', 'sh', marschner_trace_exe.full_path(), bundled],
    depends : marschner_trace_exe,
    suite : 'trace', timeout : 120, workdir : meson.current_build_dir())
endif

if get_option('tests')
  test('trace-cli', find_program('python3'),
    args : [files('test_cli.py'), marschner_trace_exe, meson.current_build_dir() / 'test-cli-work'],
    suite : 'trace', timeout : 120)
endif

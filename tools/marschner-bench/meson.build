# C, with traced tables read through tools/tables (traced_table.cpp, C++) and
# its outputs written through output_files.
marschner_bench_exe = executable('marschner-bench', 'main.c', 'features.c', 'dirs.c', 'sampling.c',
  'traced_table.cpp',
  include_directories : include_directories('../common'),
  dependencies : [marschner_dep, model_quad_dep, scene_file_dep, tables_dep, output_files_dep,
                  cli_dep, m_dep, share_dir_dep],
  override_options : ['cpp_std=c++17'],
  install_rpath : tools_rpath,
  install : true)

if get_option('tests')
  test('bench-cli', find_program('python3'),
    args : [files('test_cli.py'), marschner_bench_exe, marschner_trace_exe,
            meson.current_build_dir() / 'test-cli-work', openexr_dep.found() ? 'exr' : 'csv'],
    suite : 'tools', timeout : 600, priority : test_priority['bench-cli'])
endif

marschner_plan_exe = executable('marschner-plan', 'main.c', 'verify.c',
  include_directories : include_directories('../common'),
  dependencies : [scene_file_dep, params_json_dep, cli_dep, marschner_dep, m_dep, share_dir_dep],
  install_rpath : tools_rpath,
  install : true)

if get_option('tests')
  test('plan-cli', find_program('python3'),
    args : [files('test_cli.py'), marschner_plan_exe, meson.project_source_root() / 'examples/scenes',
            meson.current_build_dir() / 'test-cli-work'],
    suite : 'tools')
endif

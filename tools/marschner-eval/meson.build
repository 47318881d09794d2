marschner_eval_exe = executable('marschner-eval', 'main.c',
  dependencies : [params_json_dep, cli_dep, m_dep, share_dir_dep],
  install_rpath : tools_rpath,
  install : true)

# The 1.3 options and parameter-file keys (melanin, longitudinal, glint mode, features).
if get_option('tests')
  test('eval_cli', find_program('python3'),
    args : [files('test_cli.py'), marschner_eval_exe],
    suite : 'tools')
endif

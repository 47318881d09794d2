marschner_eval_exe = executable('marschner-eval', 'main.c', 'params_json.c',
  dependencies : [marschner_dep, m_dep],
  install : true)

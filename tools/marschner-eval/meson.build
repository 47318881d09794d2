marschner_eval_exe = executable('marschner-eval', 'main.c',
  dependencies : [marschner_dep, m_dep],
  install : true)

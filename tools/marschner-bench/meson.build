marschner_bench_exe = executable('marschner-bench', 'main.c', 'features.c',
  dependencies : [marschner_dep, model_quad_dep, m_dep],
  install : false)

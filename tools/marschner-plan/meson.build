marschner_plan_exe = executable('marschner-plan', 'main.c', 'scene_file.c', 'verify.c',
  dependencies : [marschner_dep, m_dep],
  install : true)

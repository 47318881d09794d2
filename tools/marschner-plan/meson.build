marschner_plan_exe = executable('marschner-plan', 'main.c', 'scene_file.c', 'verify.c',
  include_directories : include_directories('../common'),
  dependencies : [marschner_dep, m_dep],
  install : true)

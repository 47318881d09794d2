marschner_bench_exe = executable('marschner-bench', 'main.c', 'features.c', 'dirs.c', 'sampling.c',
  include_directories : include_directories('../common'),
  dependencies : [marschner_dep, model_quad_dep, scene_file_dep, m_dep, share_dir_dep],
  install_rpath : tools_rpath,
  install : true)

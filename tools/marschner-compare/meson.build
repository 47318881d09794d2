# The model against the traced fiber: links libmarschner through its public header.
marschner_compare_exe = executable('marschner-compare', 'main.cpp',
  dependencies : [marschner_dep, trace_dep, tables_dep, output_files_dep, cli_dep, share_dir_dep],
  override_options : ['cpp_std=c++17'],
  install_rpath : tools_rpath,
  install : true)

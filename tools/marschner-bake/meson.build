# Baked tables for shaders: the tool needs OpenEXR (tools/tables' openexr_dep);
# the reference sampler is plain C.
bake_sampler_lib = static_library('marschner_bake_sampler', 'sampler.c',
  dependencies : m_dep, install : false)

if openexr_dep.found()
  bake_lib = static_library('marschner_bake', 'bake.cpp',
    link_with : bake_sampler_lib,
    dependencies : [marschner_dep, openexr_dep, output_files_dep],
    override_options : ['cpp_std=c++17'],
    install : false)
  marschner_bake_exe = executable('marschner-bake', 'main.cpp',
    link_with : [bake_lib, bake_sampler_lib],
    dependencies : [marschner_dep, openexr_dep, output_files_dep, params_json_dep, scene_file_dep, cli_dep,
                    share_dir_dep],
    override_options : ['cpp_std=c++17'],
    install_rpath : tools_rpath,
    install : true)
  if get_option('tests')
    test_bake_exe = executable('test-bake', 'test_bake.cpp',
      link_with : [bake_lib, bake_sampler_lib],
      dependencies : [marschner_dep, openexr_dep, output_files_dep, m_dep],
      override_options : ['cpp_std=c++17'])
    test('bake', test_bake_exe, suite : 'bake', timeout : 120,
      workdir : meson.current_build_dir(), priority : test_priority['bake'])
    test('bake-cli', find_program('python3'),
      args : [files('test_cli.py'), marschner_bake_exe,
              meson.project_source_root() / 'examples/scenes/blond-backlit.scene',
              meson.current_build_dir() / 'test-cli-work'],
      suite : 'bake', timeout : 120, priority : test_priority['bake-cli'])
  endif
endif

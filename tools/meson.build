# Command-line tools. Each lives in a folder of its own; common/ holds what they share.

# Installed tools find the installed library from their own folder, wherever the
# prefix is: bindir/../libdir.
tools_rpath = '$ORIGIN/../' + get_option('libdir')

# The command-line conventions and the option parser every tool uses (C).
cli_lib = static_library('marschner_cli', 'common/cli.c', dependencies : m_dep, install : false)
cli_dep = declare_dependency(link_with : cli_lib, include_directories : include_directories('common'))

# What the tools' help names is installed under the prefix's share/marschner: the
# documents, the example scenes and the bundled tables (top-level meson.build);
# each tool's help ends by saying where (common/share_dir.h).
share_dir = get_option('datadir') / 'marschner'
share_dir_dep = declare_dependency(
  compile_args : ['-DMARSCHNER_SHARE_DIR="@0@"'.format(get_option('prefix') / share_dir)],
  include_directories : include_directories('common'))

# The parameter file of docs/fit.md (C).
params_json_lib = static_library('marschner_params_json', 'common/params_json.c',
  link_with : cli_lib, dependencies : [marschner_dep, m_dep], install : false)
params_json_dep = declare_dependency(link_with : params_json_lib,
  include_directories : include_directories('common'), dependencies : marschner_dep)

# The scene file of docs/plan.md (C).
scene_file_lib = static_library('marschner_scene_file', 'common/scene_file.c',
  link_with : cli_lib, dependencies : [marschner_dep, m_dep], install : false)
scene_file_dep = declare_dependency(link_with : scene_file_lib,
  include_directories : include_directories('common'), dependencies : marschner_dep)

subdir('marschner-eval')
subdir('marschner-plan')

# The ray tracer, the report and the table module they share are C++17.
if add_languages('cpp', required : get_option('tools'), native : false)
  # All outputs or none, never an input overwritten (C++).
  output_files_lib = static_library('marschner_output_files', 'common/output_files.cpp',
    override_options : ['cpp_std=c++17'], install : false)
  output_files_dep = declare_dependency(link_with : output_files_lib,
    include_directories : include_directories('common'))
  if get_option('tests')
    test('output_files', executable('test-output-files', 'common/test_output_files.cpp',
      dependencies : output_files_dep, override_options : ['cpp_std=c++17']), suite : 'tables')
  endif
  subdir('tables')
  subdir('marschner-trace')
  # marschner-bench is C; it reads traced tables through tools/tables and writes
  # through output_files.
  if have_model_quad
    subdir('marschner-bench')
  endif
  subdir('marschner-compare')
  subdir('marschner-fit')
  subdir('marschner-bake')
endif

# One command-line convention for every tool this build has (tools/common/cli.h).
if get_option('tests')
  convention_args = [files('test_conventions.py')]
  foreach name : ['marschner_eval_exe', 'marschner_plan_exe', 'marschner_bench_exe',
                  'marschner_trace_exe', 'marschner_bake_exe', 'marschner_fit_exe',
                  'marschner_compare_exe']
    if is_variable(name)
      exe = get_variable(name)
      convention_args += [exe.name() + '=' + exe.full_path()]
    endif
  endforeach
  test('tool-conventions', find_program('python3'), args : convention_args, suite : 'tools',
    timeout : 120)
endif

# A full disk (RLIMIT_FSIZE) fails every tool that writes files, with its outputs
# left as they were and no temporary file behind: a test per tool.
if get_option('tests')
  foreach name : ['marschner_trace_exe', 'marschner_fit_exe', 'marschner_bench_exe',
                  'marschner_bake_exe', 'marschner_compare_exe']
    if is_variable(name)
      exe = get_variable(name)
      test('full-disk-' + exe.name().substring(10), find_program('python3'),
        args : [files('test_full_disk.py'), exe.name(), exe.full_path(),
                meson.current_build_dir() / 'full-disk-' + exe.name(),
                meson.project_source_root() / 'data/brown-fiber.csv',
                openexr_dep.found() ? 'exr' : 'csv'],
        depends : exe, suite : 'tools', timeout : 300,
        priority : test_priority.get('full-disk-' + exe.name().substring(10), 0))
    endif
  endforeach
endif

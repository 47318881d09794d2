# The fitting tool: Ceres Solver through the library's analytic gradient. Debian's
# Ceres CMake config names a static library and meson drops its SuiteSparse link
# entries, so Ceres is found as a plain library beside glog and eigen3.
cxx = meson.get_compiler('cpp')
ceres_lib = cxx.find_library('ceres', required : get_option('fit'),
  has_headers : ['ceres/ceres.h'],
  header_include_directories : include_directories('/usr/include/eigen3'))
glog_dep = dependency('libglog', required : get_option('fit'))
eigen_dep = dependency('eigen3', required : get_option('fit'))

if ceres_lib.found() and glog_dep.found() and eigen_dep.found()
  fit_deps = [marschner_dep, tables_dep, output_files_dep, cli_dep, ceres_lib, glog_dep, eigen_dep]
  fit_lib = static_library('marschner_fit', 'fit.cpp', 'parameters.cpp', 'report.cpp',
    'synthetic.cpp',
    dependencies : fit_deps,
    override_options : ['cpp_std=c++17'],
    install : false)
  marschner_fit_exe = executable('marschner-fit', 'main.cpp',
    link_with : fit_lib,
    dependencies : [fit_deps, share_dir_dep],
    override_options : ['cpp_std=c++17'],
    install_rpath : tools_rpath,
    install : true)
endif

if get_option('tests') and ceres_lib.found() and glog_dep.found() and eigen_dep.found()
  test_fit_exe = executable('test-fit', 'test_fit.cpp',
    link_with : fit_lib,
    dependencies : fit_deps,
    override_options : ['cpp_std=c++17'])
  test('fit_statistics', test_fit_exe, args : [meson.project_source_root() / 'data/brown-fiber.csv'],
    # 50 s on an idle 2-core machine, twice that beside other tests
    suite : 'fit', timeout : 300, priority : test_priority['fit_statistics'])
endif

if get_option('tests') and ceres_lib.found() and glog_dep.found() and eigen_dep.found()
  test('fit_cli', find_program('python3'),
    args : [files('test_cli.py'), marschner_fit_exe, marschner_eval_exe, marschner_trace_exe,
            meson.project_source_root() / 'data/brown-fiber.csv',
            meson.current_build_dir() / 'test-cli-work'],
    suite : 'fit', timeout : 120, priority : test_priority['fit_cli'])
endif

if get_option('tests') and ceres_lib.found() and glog_dep.found() and eigen_dep.found()
  test_fit_traced_exe = executable('test-fit-traced', 'test_traced.cpp',
    link_with : fit_lib,
    dependencies : fit_deps,
    override_options : ['cpp_std=c++17'])
  # Traces its fibers, then fits them: the fast form 5 of them (50 s alone), the full
  # form (.ci/run) all 7 (95 s)
  test('fit_traced', test_fit_traced_exe,
    args : [marschner_trace_exe, meson.current_build_dir() / 'test-traced-work'],
    suite : 'fit', timeout : 600, priority : test_priority['fit_traced'])
  test('fit_traced-full', test_fit_traced_exe,
    args : [marschner_trace_exe, meson.current_build_dir() / 'test-traced-work-full', '--full'],
    suite : ['fit', 'full'], timeout : 900, priority : test_priority['fit_traced-full'])
endif

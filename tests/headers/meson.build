# Every public header compiles alone, and marschner.h with all of them, as C99,
# C11 and C++17 with -Wall -Wextra -Werror -pedantic; C++ callers get C linkage.
header_names = ['export.h', 'version.h', 'result.h', 'params.h', 'model.h', 'eval.h',
                'gradient.h', 'plan.h', 'table.h', 'sample.h', 'marschner.h']
header_include_dir = meson.project_source_root() / 'libmarschner/include'
header_compilers = {'c99' : cc, 'c11' : cc}
if add_languages('cpp', required : false, native : false)
  header_compilers += {'c++17' : meson.get_compiler('cpp')}
else
  message('no C++ compiler: the C++17 header tests are not registered')
endif

foreach std, compiler : header_compilers
  foreach header : header_names
    test('header-@0@-@1@'.format(header.replace('.h', ''), std), python3,
      args : [files('compile_header.py'), '--std', std, '--include-dir', header_include_dir,
              '--header', header, '--', compiler.cmd_array()],
      suite : 'headers')
  endforeach
  test('header-macros-@0@'.format(std), python3,
    args : [files('compile_header.py'), '--std', std, '--include-dir', header_include_dir,
            '--use', files('use_macros.c'), '--', compiler.cmd_array()],
    suite : 'headers')
endforeach

if 'c++17' in header_compilers
  cxx_linkage_exe = executable('cxx-linkage', 'cxx_linkage.cpp',
    dependencies : marschner_dep,
    override_options : ['cpp_std=c++17'])
  test('cxx-linkage', cxx_linkage_exe, suite : 'headers')
endif

# The list above names every public header: a new header gets these tests too.
test('header-list-complete', python3,
  args : [files('list_complete.py'), meson.project_source_root() / 'libmarschner/include/marschner',
          header_names],
  suite : 'headers')

# The C99 core: libm only.
core_inc = include_directories('include')

core_sources = files(
  'src/attenuation.c',
  'src/azimuthal.c',
  'src/azimuthal_ellipse.c',
  'src/cubic.c',
  'src/eval.c',
  'src/eval_dirs.c',
  'src/gradient.c',
  'src/exit_angle.c',
  'src/exit_cubic.c',
  'src/exit_exact.c',
  'src/exit_ellipse.c',
  'src/frame.c',
  'src/longitudinal.c',
  'src/model.c',
  'src/params.c',
  'src/plan.c',
  'src/power.c',
  'src/result.c',
  'src/table.c',
  'src/version.c',
)

version_script = meson.current_source_dir() / 'src/libmarschner.map'

# Objects built once, hidden by default; the shared library takes them whole and
# the tests of internal pieces link them directly.
core_static = static_library('marschner_core', core_sources,
  include_directories : core_inc,
  dependencies : m_dep,
  gnu_symbol_visibility : 'hidden',
  c_args : ['-DMARSCHNER_BUILDING_LIBRARY'],
  pic : true,
  install : false)

# In the wheel the file is libmarschner.so.1 itself: a wheel holds no symlinks, and
# the extension asks for the soname.
lib_version = python_package ? {} : {'version' : meson.project_version()}
libmarschner = library('marschner',
  kwargs : lib_version,
  link_whole : core_static,
  include_directories : core_inc, # also puts include/ into the uninstalled .pc
  dependencies : m_dep,
  soversion : '1',
  install_dir : lib_install_dir,
  link_args : ['-Wl,--version-script=' + version_script],
  link_depends : files('src/libmarschner.map'),
  install : true)

install_headers(
  'include/marschner/marschner.h',
  'include/marschner/export.h',
  'include/marschner/version.h',
  'include/marschner/result.h',
  'include/marschner/params.h',
  'include/marschner/model.h',
  'include/marschner/eval.h',
  'include/marschner/gradient.h',
  'include/marschner/plan.h',
  'include/marschner/table.h',
  subdir : 'marschner')

marschner_dep = declare_dependency(
  link_with : libmarschner,
  include_directories : core_inc)

# For tests of internal pieces: the same objects, with the private headers.
marschner_internal_dep = declare_dependency(
  link_with : core_static,
  include_directories : [core_inc, include_directories('src')],
  dependencies : m_dep)

pkg = import('pkgconfig')
pkg.generate(libmarschner,
  name : 'marschner',
  filebase : 'marschner',
  description : 'Light scattering from human hair fibers (Marschner et al. 2003)')
